#include "grft/front/model.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>

#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/media/wedge_model.hpp"

namespace grft {

namespace {

bool is_file(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : slash == 0 ? std::string("/") : path.substr(0, slash);
}

std::string real_dir(const char* path) {
  if (!path || !*path) return {};
  char* real = ::realpath(path, nullptr);
  if (!real) return {};
  std::string p(real);
  std::free(real);
  return parent_dir(p);
}

// The folders of the code that holds this function: the shared object or Python module
// (dladdr), and the running program (/proc/self/exe: dladdr names the main program by the
// argv[0] it was started with, which may be a bare name found on PATH). Either may be empty.
std::vector<std::string> own_dirs() {
  std::vector<std::string> dirs;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&own_dirs), &info) != 0) dirs.push_back(real_dir(info.dli_fname));
  const std::string exe = real_dir("/proc/self/exe");
  if (!exe.empty() && (dirs.empty() || dirs[0] != exe)) dirs.push_back(exe);
  return dirs;
}

// Whether a table file holds a generic table (its first line that is not a comment starts with
// beta_deg).
bool is_generic_file(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    return t.rfind("beta_deg", 0) == 0;
  }
  return false;
}

const char* law_words(LawKind k) {
  switch (k) {
    case LawKind::wedge: return "the paper's wedge model";
    case LawKind::plate_table: return "a plate table";
    case LawKind::li2013: return "Li 2013";
    case LawKind::rft3d: return "3D-RFT";
    case LawKind::generic: return "a generic table";
  }
  return "?";
}

// The file a model or table names, found among the shipped data if it is not a path that
// exists; an error naming the option if neither has it.
std::string readable(const std::string& file, const std::string& what) {
  const std::string found = find_data_file(file);
  if (!is_file(found)) {
    std::string where;
    for (const auto& d : data_search_path()) where += (where.empty() ? "" : ", ") + d;
    throw InputError(what + ": cannot open '" + file + "' for reading (looked for it as given and in " + where + ")");
  }
  return found;
}

void refuse_unless(bool reads, const std::optional<double>& v, const char* key, const char* owner, const ModelSpec& s,
                   const ModelName& n, const char* why = "") {
  if (v && !reads)
    throw InputError(option_name(key, s.spelling) + " is " + owner + "'s parameter: the model '" + s.model + "' (" +
                     law_words(n.kind) + ") does not read it (given " + format_double(*v) + ")" + why);
}

}  // namespace

std::string option_name(const std::string& keyword, Spelling spelling) {
  if (spelling == Spelling::c_field)
    return keyword == "table" ? "table_csv" : keyword == "model" ? "model_name" : keyword;
  if (spelling == Spelling::keyword) return keyword;
  std::string s = "--" + keyword;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

const char* model_names_2d() {
  return "wedge, table (with a plate table), li2013, a plate table FILE.csv, or a generic table (generic:FILE, "
         "generic-leading:FILE, or FILE.csv)";
}

const char* model_names_3d() {
  return "wedge, table (with a plate table), li2013, rft3d, a plate table FILE.csv, or a generic table (generic:FILE, "
         "generic-leading:FILE, or FILE.csv)";
}

ModelName parse_model_name(const std::string& model, Spelling spelling) {
  const std::string opt = option_name("model", spelling);
  ModelName n;
  if (model == "wedge") return n;
  if (model == "table") return n.kind = LawKind::plate_table, n;
  if (model == "li2013") return n.kind = LawKind::li2013, n;
  if (model == "rft3d") return n.kind = LawKind::rft3d, n;
  n.kind = LawKind::generic;
  for (const auto& [name, face] : {std::pair<std::string, GenericFace>{"generic", GenericFace::whole},
                                   {"generic-whole", GenericFace::whole},
                                   {"generic-leading", GenericFace::leading}}) {
    n.face = face;
    if (model == name) return n;  // the table given as an object
    if (model.rfind(name + ":", 0) == 0) {
      n.file = model.substr(name.size() + 1);
      if (n.file.empty()) throw InputError(opt + " " + model + ": no file after '" + name + ":'");
      return n;
    }
  }
  const std::string found = find_data_file(model);
  if (model.empty() || !is_file(found))
    throw InputError(opt + " '" + model + "': not a model name, and cannot open '" + model +
                     "' for reading (as given or among the shipped data); expected " + model_names_3d() +
                     " (rft3d in 3D only)");
  n.file = model;
  n.kind = is_generic_file(found) ? LawKind::generic : LawKind::plate_table;
  n.face = GenericFace::whole;
  return n;
}

double checked_lead_ramp(double w, Spelling spelling) {
  if (!valid_lead_ramp(w))
    throw InputError(option_name("lead_ramp", spelling) + " " + kLeadRampRule + ", got " + format_double(w));
  return w;
}

std::optional<double> checked_underside_weight(std::optional<double> w, Spelling spelling) {
  if (w && !valid_underside_weight(*w))
    throw InputError(option_name("underside_weight", spelling) + " " + kUndersideWeightRule + ", got " +
                     format_double(*w));
  return w;
}

namespace {

// Every refusal of check_model_spec, with the parsed name.
ModelName checked(const ModelSpec& s, bool three_d) {
  const ModelName n = parse_model_name(s.model, s.spelling);
  const bool li = n.kind == LawKind::li2013, rft = n.kind == LawKind::rft3d;
  if (rft && !three_d)
    throw InputError(option_name("model", s.spelling) + " rft3d is a 3D law: the 2D engine (a section) takes " +
                     model_names_2d() + "; for rft3d give the body in 3D (" +
                     (s.spelling == Spelling::command ? "--body or --mesh" : "an Evaluator of a primitive or a mesh") +
                     ")");
  refuse_unless(li, s.zeta, "zeta", "Li 2013", s, n);
  if (s.tension && !li)
    throw InputError(option_name("tension", s.spelling) + " is Li 2013's rule: give it with the model li2013 (not '" +
                     s.model + "')");
  if (s.tension && *s.tension != "clipped" && *s.tension != "allowed")
    throw InputError(option_name("tension", s.spelling) + " '" + *s.tension +
                     "': expected clipped (the default) or allowed (Li 2013 as published)");
  const char* carry = ": a plate table, a generic table and li2013 carry the gravity of their measurement in their own "
                      "scale (rescale the table or zeta by g'/g for another gravity)";
  refuse_unless(rft, s.gravity, "gravity", "rft3d", s, n, carry);
  refuse_unless(rft, s.rft_density, "rft_density", "rft3d", s, n);
  refuse_unless(rft, s.rft_mu, "rft_mu", "rft3d", s, n);
  refuse_unless(rft, s.rft_mu_surface, "rft_mu_surface", "rft3d", s, n);
  // The table option names the file of the model table, or of a generic model given without
  // one (generic + table FILE is generic:FILE, for every front end).
  const bool takes_generic = n.kind == LawKind::generic && n.file.empty();
  if (takes_generic && s.plate)
    throw InputError("the model " + s.model + " reads a generic table (" + s.model +
                     ":FILE, a table file, or a generic table object), not a plate table object");
  const bool takes_plate = n.kind == LawKind::plate_table && n.file.empty();
  if ((!s.table.empty() && !takes_plate && !takes_generic) || (s.plate && !takes_plate))
    throw InputError(option_name("table", s.spelling) + " is the plate table of the model table: the model '" +
                     s.model + "' does not read it" +
                     (n.kind == LawKind::wedge
                          ? std::string(" (wedge is the paper's wedge model; for a plate table give "
                                        "the model table)")
                          : std::string()));
  if (!s.table.empty() && (s.plate || s.generic))
    throw InputError("give the table as a file or as an object, not both");
  if (s.generic && !takes_generic)
    throw InputError("a generic table object is read by the model generic only (the model '" + s.model + "' does not)");
  if (takes_generic && !s.generic && s.table.empty())
    throw InputError(option_name("model", s.spelling) + " " + s.model + " needs its table: " + s.model + ":FILE, " +
                     option_name("table", s.spelling) + " FILE, or a generic table object");
  if (s.generic && s.model != "generic")
    throw InputError("a generic table object holds the columns it was read with (whole or leading): give the model "
                     "generic, not '" + s.model + "'");
  if (s.zeta && !(std::isfinite(*s.zeta) && *s.zeta > 0))
    throw InputError(option_name("zeta", s.spelling) +
                     " must be positive and finite (N/m^3; 0.33e6 for glass beads), got " + format_double(*s.zeta));
  const auto positive = [&](const std::optional<double>& v, const char* key, const char* what) {
    if (v && !(std::isfinite(*v) && *v > 0))
      throw InputError(option_name(key, s.spelling) + " must be positive and finite (" + what + "), got " +
                       format_double(*v));
  };
  positive(s.gravity, "gravity", "m/s^2; 9.81 Earth, 1.62 Moon");
  if (s.finite_body_scale) {
    const std::string opt = option_name("finite_body_scale", s.spelling);
    if (!three_d)
      throw InputError(opt + " is a 3D correction of the slab's laws: the 2D engine's body is the plane-strain slab "
                             "the tables were measured in");
    if (rft)
      throw InputError(opt + " corrects laws measured in the plane-strain slab; rft3d was calibrated on 3D bodies "
                             "and does not read it");
    if (!(std::isfinite(*s.finite_body_scale) && *s.finite_body_scale > 0 && *s.finite_body_scale <= 10))
      throw InputError(opt + " must be in (0, 10] (a factor on the stresses; 1: none), got " +
                       format_double(*s.finite_body_scale));
  }
  positive(s.rft_density, "rft_density", "kg/m^3");
  positive(s.rft_mu, "rft_mu", "internal friction");
  if (s.rft_mu_surface && !(std::isfinite(*s.rft_mu_surface) && *s.rft_mu_surface >= 0))
    throw InputError(option_name("rft_mu_surface", s.spelling) + " must be finite and not negative, got " +
                     format_double(*s.rft_mu_surface));
  return n;
}

TensionRule tension_of(const ModelSpec& s) {
  return s.tension && *s.tension == "allowed" ? TensionRule::allowed : TensionRule::clipped;
}

PlateTable plate_of(const ModelSpec& s, const ModelName& n) {
  if (!n.file.empty()) return PlateTable::read_csv(readable(n.file, option_name("model", s.spelling)));
  if (s.plate) return *s.plate;
  if (!s.table.empty()) return PlateTable::read_csv(readable(s.table, option_name("table", s.spelling)));
  return WedgeModel(WedgeParameters::ding2011()).to_table(1.0);
}

GenericTable generic_of(const ModelSpec& s, const ModelName& n) {
  if (s.generic) return *s.generic;
  if (n.file.empty()) return GenericTable::read_csv(readable(s.table, option_name("table", s.spelling)), n.face);
  return GenericTable::read_csv(readable(n.file, option_name("model", s.spelling) + " " + s.model), n.face);
}

}  // namespace

void check_model_spec(const ModelSpec& spec, bool three_d) { checked(spec, three_d); }

Medium2D medium_2d(const ModelSpec& s) {
  const ModelName n = checked(s, false);
  switch (n.kind) {
    case LawKind::li2013:
      return Li2013(s.zeta.value_or(Li2013::kZetaGlassBeads), Li2013Coefficients::generic(), tension_of(s));
    case LawKind::generic: return generic_of(s, n);
    default: return plate_of(s, n);
  }
}

namespace {

// A table's stresses times f, its metadata saying so (Steffen's and the generic interpolants
// are homogeneous in the data, so the interpolated law is f times the original's).
PlateTable scaled(const PlateTable& t, double f) {
  std::vector<PlateRow> rows = t.rows();
  for (auto& r : rows) r.sigma_Pa *= f, r.tau_Pa *= f, r.sigma_err_Pa *= f, r.tau_err_Pa *= f;
  TableMetadata m = t.metadata();
  m.set("finite_body_scale", format_double(f));
  return PlateTable(std::move(rows), std::move(m));
}

GenericTable scaled(const GenericTable& t, double f) {
  std::vector<GenericRow> rows = t.rows();
  for (auto& r : rows) r.alpha_x *= f, r.alpha_z *= f, r.alpha_x_err *= f, r.alpha_z_err *= f;
  TableMetadata m = t.metadata();
  m.set("finite_body_scale", format_double(f));
  return GenericTable(std::move(rows), std::move(m), t.interpolant());
}

}  // namespace

Medium3D medium_3d(const ModelSpec& s) {
  const ModelName n = checked(s, true);
  const double f = s.finite_body_scale.value_or(1.0);
  switch (n.kind) {
    case LawKind::li2013:
      return Li3D(Li2013(f * s.zeta.value_or(Li2013::kZetaGlassBeads), Li2013Coefficients::generic(), tension_of(s)));
    case LawKind::rft3d: {
      Rft3D::Parameters p;
      p.bulk_density = s.rft_density.value_or(p.bulk_density);
      p.mu_internal = s.rft_mu.value_or(p.mu_internal);
      p.mu_surface = s.rft_mu_surface.value_or(p.mu_surface);
      p.gravity = s.gravity.value_or(p.gravity);
      return Rft3D(p);
    }
    case LawKind::generic: return Generic3D(f == 1.0 ? generic_of(s, n) : scaled(generic_of(s, n), f));
    default: return PlateTable3D(f == 1.0 ? plate_of(s, n) : scaled(plate_of(s, n), f));
  }
}

namespace {

std::string table_name(const ModelSpec& s) {
  const ModelName n = parse_model_name(s.model, s.spelling);
  if (!n.file.empty()) return n.file;
  if (s.plate || s.generic) return "(an object)";
  if (!s.table.empty()) return s.table;
  return "wedge model";
}

void add_table_fields(ModelReport& r, const ModelSpec& s, const TableMetadata& md) {
  r.emplace_back("table", table_name(s));
  r.emplace_back("table_source", md.get("source"));
  if (md.has("columns_read")) r.emplace_back("columns_read", md.get("columns_read"));
}

}  // namespace

ModelReport model_report(const ModelSpec& s, const Medium3D& m) {
  ModelReport r{{"model", s.model}};
  r.emplace_back("finite_body_scale", s.finite_body_scale.value_or(1.0));
  std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        if constexpr (std::is_same_v<L, PlateTable3D>) {
          r.emplace_back("law", std::string("plate table"));
          add_table_fields(r, s, law.table().metadata());
          r.emplace_back("horizontal_tolerance", kHorizontalTolerance);
        } else if constexpr (std::is_same_v<L, Li3D>) {
          r.emplace_back("law", std::string("Li 2013 (Treers 3D decomposition)"));
          r.emplace_back("zeta", law.law().zeta());
          r.emplace_back("tension", std::string(tension_name(law.law().tension())));
        } else if constexpr (std::is_same_v<L, Generic3D>) {
          r.emplace_back("law", std::string("generic table (Treers 3D decomposition)"));
          add_table_fields(r, s, law.table().metadata());
          r.emplace_back("resample_cells", static_cast<double>(law.cells()));
        } else {
          const auto& p = law.parameters();
          r.emplace_back("law", std::string("3D-RFT (Agarwal 2023)"));
          r.emplace_back("rft_density", p.bulk_density);
          r.emplace_back("rft_mu", p.mu_internal);
          r.emplace_back("rft_mu_surface", p.mu_surface);
          r.emplace_back("gravity", p.gravity);
          r.emplace_back("xi_n", law.xi_n());
        }
      },
      m);
  return r;
}

ModelReport model_report(const ModelSpec& s, const Medium2D& m) {
  ModelReport r{{"model", s.model}};
  if (const auto* t = std::get_if<PlateTable>(&m)) {
    r.emplace_back("law", std::string("plate table"));
    add_table_fields(r, s, t->metadata());
  } else if (const auto* g = std::get_if<GenericTable>(&m)) {
    r.emplace_back("law", std::string("generic table"));
    add_table_fields(r, s, g->metadata());
  } else {
    const auto& li = std::get<Li2013>(m);
    r.emplace_back("law", std::string("Li 2013"));
    r.emplace_back("zeta", li.zeta());
    r.emplace_back("tension", std::string(tension_name(li.tension())));
  }
  r.emplace_back("medium", describe(m));
  return r;
}

std::vector<std::string> data_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("GRFT_DATA_DIR"); env && *env) dirs.emplace_back(env);
  // share/grft beside the code's own folder, up to four levels up: bin/, lib/, and a Python
  // module's lib/python3.X/dist-packages/ all reach <prefix>/share/grft.
  for (std::string d : own_dirs())
    for (int up = 0; up < 4 && !d.empty() && d != "/"; ++up) {
      d = parent_dir(d);
      const std::string share = (d == "/" ? std::string() : d) + "/share/grft";
      if (std::find(dirs.begin(), dirs.end(), share) == dirs.end()) dirs.push_back(share);
    }
#ifdef GRFT_INSTALL_DATA_DIR
  dirs.emplace_back(GRFT_INSTALL_DATA_DIR);
#endif
#ifdef GRFT_SOURCE_DATA_DIR
  dirs.emplace_back(GRFT_SOURCE_DATA_DIR);
#endif
  return dirs;
}

std::string find_data_file(const std::string& name) {
  if (name.empty() || is_file(name) || name[0] == '/') return name;
  for (const auto& d : data_search_path()) {
    const std::string p = d + "/" + name;
    if (is_file(p)) return p;
  }
  return name;
}

}  // namespace grft
