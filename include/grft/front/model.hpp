#pragma once
/// The front layer's law: the one place that reads a model's name, refuses the options a law
/// does not read, finds shipped data by name, and builds the medium of the 2D or the 3D engine.
/// The command, Python, C and MuJoCo fill a ModelSpec from their own spelling and call
/// medium_2d or medium_3d; none of them parses a model name or checks an option itself, so the
/// same input gets the same medium, or the same refusal, through every door.
///
/// Model names (docs/model.md):
///   wedge                 the paper's wedge-model plate table (Ding 2011), 2D and 3D
///   table                 a plate table: the `table` file (or `plate` object); none: the wedge model
///   li2013                Li, Zhang & Goldman 2013 (zeta, tension)
///   rft3d                 Agarwal et al. 2023 (rft_density, rft_mu, rft_mu_surface, gravity), 3D only
///   generic[-whole]:FILE  a generic table's whole-plate columns (or the `generic` object, name without :FILE)
///   generic-leading:FILE  its leading-face columns
///   FILE.csv              a plate table or a generic table, told apart by its header (beta_deg)
/// A file is looked for as given, then among the shipped data (find_data_file).

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "grft/media/generic_table.hpp"
#include "grft/media/li2013.hpp"
#include "grft/media/medium.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/media/plate_table.hpp"

namespace grft {

/// How a front end spells an option in its messages: the command's --rft-density, Python's
/// keyword rft_density, C's field rft_density (and table_csv, model_name for table, model).
/// The words around it are the same.
enum class Spelling { command, keyword, c_field };

/// What a front end was given for the law. An unset option takes the law's own value; an option
/// set for a law that does not read it is refused (InputError naming the law), never ignored.
struct ModelSpec {
  std::string model = "wedge";
  std::string table;                      ///< model table: a plate table file ("": the wedge model);
                                          ///< model generic[-whole|-leading]: the generic table file
  std::optional<PlateTable> plate;        ///< model table: a plate table object instead of the file
  std::optional<GenericTable> generic;    ///< model generic / generic-whole / generic-leading: the table object
  std::optional<double> zeta;             ///< li2013: N/m^3 (default Li2013::kZetaGlassBeads)
  std::optional<std::string> tension;     ///< li2013: "clipped" (default) | "allowed"
  std::optional<double> rft_density;      ///< rft3d: bulk density rho_c (kg/m^3)
  std::optional<double> rft_mu;           ///< rft3d: internal friction
  std::optional<double> rft_mu_surface;   ///< rft3d: intruder-medium friction cap
  std::optional<double> gravity;          ///< rft3d: g (m/s^2); the tables and Li carry their measurement's own
  /// 3D only, every law but rft3d: the stresses times this factor, a finite-body correction of
  /// laws measured in the plane-strain slab (grft's DEM tables, Li's zeta fitted to them), whose
  /// 3D bodies feel 1.5-2 times more (docs/model_error.md). Unset: none (1).
  std::optional<double> finite_body_scale;
  Spelling spelling = Spelling::command;  ///< for the messages
};

/// The law a model name names, before any file is read.
enum class LawKind { wedge, plate_table, li2013, rft3d, generic };

struct ModelName {
  LawKind kind = LawKind::wedge;
  GenericFace face = GenericFace::whole;  ///< generic: which columns
  std::string file;                       ///< the table file named in the model ("" if none)
};

/// Reads a model's name (the forms above). A bare FILE is sniffed (plate or generic table).
/// Throws InputError for a name that is neither a law nor a readable file, saying what is taken.
ModelName parse_model_name(const std::string& model, Spelling spelling = Spelling::command);

/// The media, after every option is checked against the law (check_model_spec).
Medium2D medium_2d(const ModelSpec& spec);
Medium3D medium_3d(const ModelSpec& spec);

/// The refusals alone, for a front end that builds the medium later: an unknown name, an option
/// the law does not read, a value out of range. 2D refuses rft3d. Throws InputError.
void check_model_spec(const ModelSpec& spec, bool three_d);

/// An option's name as the spec's front end spells it ("zeta" -> "--zeta" or "zeta").
std::string option_name(const std::string& keyword, Spelling spelling);

/// What an underside weight must be, the words of every front end's refusal (after the option's
/// name; then ", got VALUE").
inline constexpr const char* kUndersideWeightRule =
    "must be in (0, 1] (the fraction of its force a face looking down keeps; 1: the plain sum)";

/// What a lead ramp must be (EvalOptions::lead_ramp), the words of every front end's refusal.
inline constexpr const char* kLeadRampRule = "must be in [0, 1) (a width in n.v/|v|; 0 is the law's own rule)";

/// The lead ramp, checked for every front end. Throws InputError.
double checked_lead_ramp(double w, Spelling spelling = Spelling::command);

/// The underside weight, checked for every front end: unset (the law's own) or in (0, 1].
std::optional<double> checked_underside_weight(std::optional<double> w, Spelling spelling = Spelling::command);

/// One field of a medium's report (the command's JSON "inputs", Python's describe()).
using ReportValue = std::variant<double, std::string>;
using ModelReport = std::vector<std::pair<std::string, ReportValue>>;

/// Every parameter of the medium a force used: the law's name, its file and the file's source,
/// its scale and options, in a fixed order.
ModelReport model_report(const ModelSpec& spec, const Medium3D& medium);
ModelReport model_report(const ModelSpec& spec, const Medium2D& medium);

/// The model names the engines take, for help texts and refusals.
const char* model_names_2d();
const char* model_names_3d();

/// A shipped data file by its name under data/ ("tables/dem_glass_ding2011.csv"), or any path.
/// Looked for, in order: as given (an existing file), in $GRFT_DATA_DIR, in share/grft beside
/// the library or program that holds this code (walking up from its folder, so a prefix moved
/// after install still works), in the configured install prefix, in the source tree. Returns
/// the path found, or the name unchanged if none has it (the reader then says it cannot open it).
std::string find_data_file(const std::string& name);

/// The folders find_data_file searches after the name as given, in order (for messages and docs).
std::vector<std::string> data_search_path();

}  // namespace grft
