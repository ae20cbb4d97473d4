#pragma once
/// \file media/generic_table.hpp
/// Generic plate stresses for any direction of motion: a tabulated alpha_x(beta, gamma),
/// alpha_z(beta, gamma), the stress per unit depth (N/m^3) on a small plate at attack angle
/// beta moving in direction gamma in the vertical plane, in Li, Zhang & Goldman's frame
/// (Science 2013; li2013.hpp, docs/model.md section 6): beta the plate's angle from horizontal,
/// gamma the velocity's angle from horizontal, positive downward; alpha_x > 0 opposes a motion
/// at gamma = 0. The same quantity as Li2013::generic times zeta, but measured (the DEM's
/// `grft dem generic-sweep`) instead of fitted.
///
/// The domain is [-90, 90] x [-90, 90] degrees. Every other (beta, gamma) folds into it:
///   a thin plate at beta + 180 is the same plate (beta is 180-periodic);
///   the mirror x -> -x maps (beta, gamma) to (-beta, +-180 - gamma) and alpha_x to -alpha_x.
/// So the table must honour the fold lines: the column beta = -90 equals the column beta = 90,
/// and the rows gamma = +-90 are mirror-symmetric (alpha_z even and alpha_x odd in beta). With
/// those, the interpolant below is C1 across the folds as well as inside.
///
/// Interpolants (GenericInterpolant), both cubic Hermite with slopes from the three-point
/// parabola at every node and ghost nodes beyond the domain's edges taken from the folds, both
/// exact at the nodes:
///   tensor: a tensor product in (beta, gamma); non-uniform grids allowed.
///   crease: a tensor product in (beta, u = beta + gamma), where the line gamma = -beta (the
///     plate moving edge-on, along itself) is the grid line u = 0. There the stresses have a
///     crease, a kink across the line (alpha_z is 0.000 +- 0.001 N/cm^3 at (-52.5, 45) deg and
///     0.034 at (-45, 52.5) in the DEM table), which a smooth interpolant across it smears by
///     up to 8 standard errors on the DEM's own probes. The slopes at u = 0 are one-sided, so
///     each side is C1 and the two meet C0 along the crease. It needs a uniform grid with the
///     same step in beta and gamma (the lattice (beta_i, u_k) is then made of the table's nodes
///     and their folds).
/// The default (automatic) is crease where the grid allows it, by evidence: on DEM points no
/// table was made from, in units of their standard errors, the 30-degree table misses its six
/// probes by 2.0 rms (tensor 4.6) and the 15-degree table's 108 other nodes by 3.6 (4.8); the
/// 15-degree table misses its probes by 1.4 (4.0) and the refined table's 112 extra nodes by 2.1
/// (2.5) (docs/model.md section 6, `grft table coarsen-check --against`). On Li's smooth form
/// it is 15% less accurate than tensor (both below 0.002 zeta at 15 degrees).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "grft/media/li2013.hpp"
#include "grft/media/plate_table.hpp"

namespace grft {

/// One node. Stresses per unit depth in N/m^3, Li's frame; errors one standard error (NaN:
/// none given).
struct GenericRow {
  double beta_deg;
  double gamma_deg;
  double alpha_x;
  double alpha_z;
  double alpha_x_err;
  double alpha_z_err;
};

/// Which columns of a DEM generic table to read: the whole plate (both faces and its thin
/// edges, what Li 2013 measured and fitted) or its leading face only (the `lead_` columns).
/// The whole plate is the default, by evidence: against direct DEM on the 13 two-dimensional
/// cases of scripts/model-error (docs/model_error.md) its median error |F_RFT - F_DEM| /
/// |F_DEM| is 15.1% against the leading face's 19.9% (mean 20.2% against 20.9%; better in 8
/// cases of 13). Five earlier cases (scripts/generic-vs-dem) had favoured the leading face.
enum class GenericFace { whole, leading };

/// The underside weight of a DEM generic table's whole plate, the law's default: a leading
/// element facing down (n_z < 0) keeps 85% of its force. Chosen by the model-error benchmark's
/// held-out test (docs/model_error.md, "Shadowing"): fitted on each half of its 15 cases alone,
/// both halves choose 0.85 for this law (held-out gains 2.6 +- 0.8 and 2.0 +- 0.7 points of
/// |F_RFT - F_DEM| / |F_DEM|, crease interpolant), as they did on the refined table; the median
/// over all cases falls from 15.0% to 11.4%. The same test rejects it for the leading face, the
/// DEM plate table and the 3D-RFT (their default stays 1, the plain sum), and finds Li 2013's
/// gain within the DEM's noise on one half (its default stays 1). Decided in the paper's glass
/// beads; in the rolling preset, with its own table, the same test chose 0.85-0.9 again
/// (bench/results/shadowing_rolling.csv). For tables with `# source: dem`; other sources keep the
/// plain sum.
inline constexpr double kDemWholeUndersideWeight = 0.85;

/// How the table interpolates between its nodes (see the file's comment): automatic is crease
/// on a uniform grid with one step in both angles, tensor otherwise.
enum class GenericInterpolant { automatic, tensor, crease };
/// The interpolant's name as every front end spells it: "automatic", "tensor" or "crease".
inline const char* interpolant_name(GenericInterpolant i) {
  return i == GenericInterpolant::crease ? "crease" : i == GenericInterpolant::tensor ? "tensor" : "automatic";
}

class GenericTable {
 public:
  /// Validates and builds. Throws InputError naming the row (1-based) and the problem: rows not
  /// ordered by gamma and then by strictly increasing beta, a (beta, gamma) missing from the
  /// grid (a hole) or given twice, beta or gamma outside [-90, 90], a grid that does not start
  /// at -90 and end at 90 in both angles, a beta grid that is not symmetric about 0, fewer than
  /// 3 nodes in either angle, non-finite values, negative or partly given errors, fold lines
  /// that disagree (beyond kFoldTolerance of the table's largest stress), a missing `source`,
  /// crease asked of a grid that is not uniform with one step in both angles.
  GenericTable(std::vector<GenericRow> rows, TableMetadata meta,
               GenericInterpolant interpolant = GenericInterpolant::automatic);
  /// Parses the CSV format (docs/model.md section 6): `# key: value` metadata, the header, rows.
  /// Columns: beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3 (required), and optionally
  /// alpha_x_err_N_m3, alpha_z_err_N_m3, lead_alpha_{x,z}[_err]_N_m3 (the leading face),
  /// slope_alpha_{x,z}[_err]_N_m3 (d(stress)/d(depth) where the depth varied). `face` picks
  /// the columns the table holds; the metadata key `columns_read` (whole | leading) records the
  /// choice. Errors name the file and the line.
  static GenericTable parse_csv(const std::string& text, const std::string& name = "<table>",
                                GenericFace face = GenericFace::whole,
                                GenericInterpolant interpolant = GenericInterpolant::automatic);
  static GenericTable read_csv(const std::string& path, GenericFace face = GenericFace::whole,
                               GenericInterpolant interpolant = GenericInterpolant::automatic);
  /// Li 2013's fit sampled every step_deg degrees (which must divide 90): the reference the
  /// interpolant is tested against; source li2013.
  static GenericTable from_li2013(const Li2013& law, double step_deg = 15.0);

  /// The CSV text of the held columns (metadata, header, rows).
  std::string to_csv() const;
  void write_csv(const std::string& path) const;

  /// (alpha_x, alpha_z) in N/m^3 at any beta, gamma (radians), folded into the domain.
  std::array<double, 2> alpha(double beta, double gamma) const { return alpha_at(beta, gamma); }
  /// (alpha_x, alpha_z, d alpha_x / d beta, d alpha_z / d beta, d alpha_x / d gamma,
  /// d alpha_z / d gamma) at (beta, gamma) inside the domain [-pi/2, pi/2]^2 (radians; N/m^3
  /// per rad): the interpolant and its exact derivatives. Outside the domain it throws
  /// DomainError: fold first (the fold's signs are the caller's).
  std::array<double, 6> alpha_slopes(double beta, double gamma) const;

  /// (f_x, f_z) per unit depth (N/m^3) in grft's frame on a leading element of plate angle
  /// alpha moving along +x (gamma = 0): (-alpha_x, alpha_z)(alpha, 0), as PlateTable gives it.
  std::array<double, 2> horizontal_per_depth(double alpha) const {
    const auto a = alpha_at(alpha, 0.0);
    return {-a[0], a[1]};
  }

  const std::vector<GenericRow>& rows() const;
  const std::vector<double>& betas_deg() const;
  const std::vector<double>& gammas_deg() const;
  const TableMetadata& metadata() const;
  bool has_errors() const;
  /// The interpolant in use: tensor or crease (automatic resolved).
  GenericInterpolant interpolant() const;
  /// A copy of this table (same rows and metadata) with another interpolant.
  GenericTable with_interpolant(GenericInterpolant interpolant) const;
  /// The underside weight the engines give this law when the caller names none
  /// (Options2D / EvalOptions::underside_weight unset): kDemWholeUndersideWeight for the whole
  /// plate of a DEM table (`# source: dem`, columns_read whole), 1 (the plain sum) otherwise.
  double default_underside_weight() const;

  /// Fold lines must agree to this fraction of the table's largest |alpha|.
  static constexpr double kFoldTolerance = 1e-9;

 private:
  std::array<double, 2> alpha_at(double beta, double gamma) const;
  std::array<double, 6> interpolate(double beta, double gamma, bool slopes) const;
  std::array<double, 6> interpolate_crease(double beta, double gamma, bool slopes) const;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// The measured points of a generic table or of its probes file (grft dem generic-sweep's
/// OUT.probes.csv): the columns beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3 and their
/// _err_ columns (required: these are data to check an interpolant against), any others
/// ignored; no grid is needed. Errors name the file and line.
std::vector<GenericRow> read_generic_points(const std::string& path);

/// Li 2013's nine-term Fourier form fitted to a generic table: linear least squares (GSL
/// gsl_multifit_wlinear with unit weights) of the nine products zeta * c over the table's
/// independent nodes (beta = -90 is the beta = 90 column, and at gamma = +-90 only beta >= 0:
/// the rest are mirror copies), alpha_z's five terms and alpha_x's four separately. Unweighted
/// because on DEM tables the form's misfit dominates the statistical errors (chi^2 per degree of
/// freedom far above 1): weighting by those errors would let the quietest nodes (slow upward
/// motions) decide the fit. zeta = the fit's alpha_z(0, pi/2); the coefficients are the products
/// over zeta (alpha_z(0, pi/2) = 1, Li's normalisation); their errors by the delta method from
/// the covariance scaled by the residual variance (misfit and noise together).
/// Whether a node of a table validated by GenericTable is independent of the others: not at
/// beta = -90 (the beta = 90 column) and, at gamma = +-90, not at beta < 0 (the mirror copies of
/// beta > 0). What fits, and checks against other data, should count once.
inline bool independent_node(const GenericRow& r) {
  return r.beta_deg != -90.0 && !((r.gamma_deg == 90.0 || r.gamma_deg == -90.0) && r.beta_deg < 0.0);
}

struct Li2013Fit {
  Li2013Coefficients coefficients;  ///< normalised
  Li2013Coefficients errors;        ///< one standard error of each (from the table's errors)
  double zeta = 0, zeta_err = 0;    ///< N/m^3
  double rms_x = 0, rms_z = 0;      ///< rms residual of alpha_x and alpha_z over the nodes (N/m^3)
  double chi2_dof = 0;              ///< chi^2 per degree of freedom (NaN without table errors)
  std::size_t nodes = 0;
  /// Universality (Li's recipe): the table's own zeta, its interpolated alpha_z(0, pi/2) (N/m^3),
  /// and the rms over the independent nodes of (table / zeta_table - Li's published generic
  /// form) and of (table - this fit) / zeta_table, both in units of zeta_table (NaN if
  /// zeta_table <= 0).
  double zeta_table = 0, shape_rms_published = 0, shape_rms_fit = 0;
  /// The fitted law, for any engine.
  Li2013 law() const;
};
Li2013Fit fit_li2013(const GenericTable& table);

}  // namespace grft
