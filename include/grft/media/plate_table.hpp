#pragma once
/// \file media/plate_table.hpp
/// Plate stress tables: the paper's sigma(alpha), tau(alpha) for a thin plate dragged
/// horizontally (+x) at reference depth d (Ding, Gravish & Goldman, PRL 2011, Fig. 2).
///
/// Convention (docs/model.md section 1): alpha in [0, pi] is the plate's tangent angle from the
/// direction of motion; the leading normal is n = (sin a, 0, -cos a) and the up-the-plate
/// tangent t = (cos a, 0, sin a); the stress on the leading face is f = -sigma n + tau t, so
///   f_x = -sigma sin a + tau cos a,   f_z = sigma cos a + tau sin a.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace grft {

/// Provenance of a table: ordered `# key: value` pairs. `depth_m` (reference depth d, m) and
/// `source` (dem | wedge | li2013 | experiment | file) are required; recommended keys are
/// listed in docs/model.md (medium, grain_diameter_m, grain_density_kg_m3, plate_length_m,
/// plate_width_m, speed_m_s, ...).
class TableMetadata {
 public:
  TableMetadata() = default;
  /// Sets (or replaces) a key. Keys are [A-Za-z0-9_.-]+, values one line.
  void set(const std::string& key, const std::string& value);
  /// Value of `key`, or throws InputError naming the missing key.
  const std::string& get(const std::string& key) const;
  bool has(const std::string& key) const;
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

/// The angles 0, step, ..., 180 degrees (exactly 180 i / n) of a uniform table. Throws
/// InputError naming `what` unless step_deg > 0 divides 180 into at least 2 whole steps.
std::vector<double> alpha_grid_deg(double step_deg, const std::string& what);

/// One tabulated angle. Stresses in Pa at the table's reference depth; the errors are one
/// standard error (NaN where the source gives none).
struct PlateRow {
  double alpha_deg;
  double sigma_Pa;
  double tau_Pa;
  double sigma_err_Pa;
  double tau_err_Pa;
};

/// An immutable, validated plate stress table with a monotone interpolant. Copies share the
/// data (cheap). Evaluation is thread-safe.
///
/// Interpolant: GSL's Steffen method (gsl_interp_steffen) on sigma and on tau separately:
/// piecewise cubic, C1, exact at the rows, monotone between rows and never overshooting them
/// (no spurious negative sigma near alpha = 0 or 180 where sigma falls steeply, no spurious
/// sign changes of tau). The table must span [0, 180] degrees exactly, so there is no
/// extrapolation; asking outside [0, pi] (beyond a rounding allowance of 1e-12 rad) throws.
class PlateTable {
 public:
  /// Validates and builds. Throws InputError naming the row (1-based) and the problem: fewer
  /// than 3 rows, alpha not strictly increasing, first row not at 0 or last not at 180 degrees,
  /// non-finite values, negative sigma (allowed only for source li2013, whose two-sided plate
  /// law gives sigma < 0 on upward-facing leading faces) or negative errors, errors given for some rows only,
  /// missing depth_m or source, depth_m not a positive number.
  PlateTable(std::vector<PlateRow> rows, TableMetadata meta);

  /// Parses the CSV format (docs/model.md section 2). `name` is used in messages (a path).
  /// Errors name the line: "<name>:<line>: <problem>".
  static PlateTable parse_csv(const std::string& text, const std::string& name = "<table>");
  /// Reads a CSV file; errors name the path and line.
  static PlateTable read_csv(const std::string& path);
  /// The CSV text: metadata, header, rows (error columns only if the table has errors).
  std::string to_csv() const;
  /// Writes the CSV atomically (a temporary file renamed when complete).
  void write_csv(const std::string& path) const;

  /// Normal stress on the leading face at reference depth (Pa); alpha in radians.
  double sigma(double alpha) const;
  /// Shear stress along t = (cos a, 0, sin a) at reference depth (Pa).
  double tau(double alpha) const;
  /// Lab-frame stress components at reference depth (Pa), by the convention above.
  double fx(double alpha) const;
  double fz(double alpha) const;
  /// Effective plate friction tau/sigma. Throws DomainError where sigma = 0.
  double mu_eff(double alpha) const;
  /// (f_x, f_z) / d: the stress per unit depth (N/m^3) that the integration engine scales by
  /// each element's depth (paper: F_z = int f_z(alpha) (z/d) dA).
  std::array<double, 2> horizontal_per_depth(double alpha) const;

  double depth() const;  ///< reference depth d (m)
  /// d/dalpha of horizontal_per_depth (N/m^3 per rad), from the interpolant's own derivative
  /// (continuous: Steffen's cubic is C1). Where sigma is clamped at 0 (an interpolated
  /// negative, only for signed-sigma sources) the clamp's one-sided slope 0 is used.
  std::array<double, 2> horizontal_per_depth_derivative(double alpha) const;
  const TableMetadata& metadata() const;
  const std::vector<PlateRow>& rows() const;
  bool has_errors() const;  ///< whether rows carry sigma_err_Pa, tau_err_Pa

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  double check_alpha(double alpha) const;
};

}  // namespace grft
