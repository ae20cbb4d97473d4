#include "grft/media/plate_table.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "interp.hpp"
#include "table_csv.hpp"

namespace grft {

namespace {
const char* const kKnownSources[] = {"dem", "wedge", "li2013", "experiment", "file"};
constexpr double kAlphaRoundingRad = 1e-12;  // allowance for alpha computed from normals
constexpr double kEndToleranceDeg = 1e-9;    // first/last rows must sit at 0 and 180 degrees


}  // namespace

std::vector<double> alpha_grid_deg(double step_deg, const std::string& what) {
  require_positive(step_deg, what.c_str());
  const double nd = 180.0 / step_deg;
  const long n = std::lround(nd);
  if (!(n >= 2 && std::abs(nd - static_cast<double>(n)) < 1e-9 * nd))
    throw InputError(what + " " + format_double(step_deg) + " must divide 180 degrees into at least 2 whole steps");
  std::vector<double> a(static_cast<std::size_t>(n) + 1);
  for (long i = 0; i <= n; ++i)
    a[static_cast<std::size_t>(i)] = 180.0 * static_cast<double>(i) / static_cast<double>(n);
  return a;
}

// ------------------------------------------------------------------ TableMetadata
void TableMetadata::set(const std::string& key, const std::string& value) {
  if (!detail::valid_metadata_key(key))
    throw InputError("metadata key '" + key + "' is not valid: expected letters, digits, _ . -");
  if (value.find('\n') != std::string::npos || value.find('\r') != std::string::npos)
    throw InputError("metadata value for '" + key + "' must be a single line");
  for (auto& kv : entries_)
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  entries_.emplace_back(key, value);
}

bool TableMetadata::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& kv) { return kv.first == key; });
}

const std::string& TableMetadata::get(const std::string& key) const {
  for (const auto& kv : entries_)
    if (kv.first == key) return kv.second;
  throw InputError("table metadata has no '" + key + "' entry (expected a line '# " + key + ": ...')");
}

// ------------------------------------------------------------------ PlateTable
struct PlateTable::Impl {
  std::vector<PlateRow> rows;
  TableMetadata meta;
  double depth = 0;
  bool has_errors = false;
  bool signed_sigma = false;  // source li2013: sigma may be negative
  std::unique_ptr<detail::SteffenInterp> sigma, tau;
};

PlateTable::PlateTable(std::vector<PlateRow> rows, TableMetadata meta) {
  auto impl = std::make_shared<Impl>();
  const auto fail = [](std::size_t i, const std::string& what) {
    throw InputError("row " + std::to_string(i + 1) + ": " + what);
  };
  if (rows.size() < 3)
    throw InputError("plate table has " + std::to_string(rows.size()) +
                     " rows; the Steffen interpolant needs at least 3 (0 to 180 degrees)");
  const bool errs = std::isfinite(rows[0].sigma_err_Pa) || std::isfinite(rows[0].tau_err_Pa);
  // Li 2013 treats a plate as two-sided: on an upward-facing leading face (alpha > ~140 deg) it
  // pushes up, which is sigma < 0 in the one-sided convention. Only such tables may go negative.
  const bool signed_sigma = meta.has("source") && meta.get("source") == "li2013";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PlateRow& r = rows[i];
    if (!std::isfinite(r.alpha_deg)) fail(i, "alpha_deg is not a finite number");
    if (!std::isfinite(r.sigma_Pa)) fail(i, "sigma_Pa is not a finite number");
    if (!std::isfinite(r.tau_Pa)) fail(i, "tau_Pa is not a finite number");
    if (r.alpha_deg < 0.0 || r.alpha_deg > 180.0)
      fail(i, "alpha_deg " + format_double(r.alpha_deg) + " is outside [0, 180]");
    if (r.sigma_Pa < 0.0 && !signed_sigma)
      fail(i, "sigma_Pa " + format_double(r.sigma_Pa) +
                  " is negative; normal stress on the leading face must be >= 0");
    if (i > 0 && !(r.alpha_deg > rows[i - 1].alpha_deg))
      fail(i, "alpha_deg " + format_double(r.alpha_deg) + " is not greater than the previous row's " +
                  format_double(rows[i - 1].alpha_deg) + "; rows must be sorted by strictly increasing alpha");
    const bool row_errs = std::isfinite(r.sigma_err_Pa) || std::isfinite(r.tau_err_Pa);
    if (row_errs != errs) fail(i, "error columns must be given for every row or for none");
    if (errs) {
      if (!std::isfinite(r.sigma_err_Pa) || r.sigma_err_Pa < 0.0)
        fail(i, "sigma_err_Pa must be a finite number >= 0");
      if (!std::isfinite(r.tau_err_Pa) || r.tau_err_Pa < 0.0)
        fail(i, "tau_err_Pa must be a finite number >= 0");
    }
  }
  if (std::abs(rows.front().alpha_deg) > kEndToleranceDeg)
    fail(0, "the table starts at alpha_deg " + format_double(rows.front().alpha_deg) +
                "; it must cover [0, 180] (first row at 0)");
  if (std::abs(rows.back().alpha_deg - 180.0) > kEndToleranceDeg)
    fail(rows.size() - 1, "the table ends at alpha_deg " + format_double(rows.back().alpha_deg) +
                              "; it must cover [0, 180] (last row at 180)");

  const std::string& depth_text = meta.get("depth_m");
  double d = 0;
  if (!parse_double(depth_text, d) || !std::isfinite(d) || !(d > 0.0))
    throw InputError("metadata depth_m '" + depth_text + "' must be a positive number of metres");
  const std::string& src = meta.get("source");
  if (std::find(std::begin(kKnownSources), std::end(kKnownSources), src) == std::end(kKnownSources))
    throw InputError("metadata source '" + src + "' is not one of dem, wedge, li2013, experiment, file");

  std::vector<double> x(rows.size()), s(rows.size()), t(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    x[i] = deg2rad(rows[i].alpha_deg);
    s[i] = rows[i].sigma_Pa;
    t[i] = rows[i].tau_Pa;
  }
  x.front() = 0.0;  // ends pinned exactly (within kEndToleranceDeg above)
  x.back() = kPi;
  impl->sigma = std::make_unique<detail::SteffenInterp>(x, s);
  impl->tau = std::make_unique<detail::SteffenInterp>(std::move(x), std::move(t));
  impl->rows = std::move(rows);
  impl->meta = std::move(meta);
  impl->depth = d;
  impl->has_errors = errs;
  impl->signed_sigma = signed_sigma;
  impl_ = std::move(impl);
}

PlateTable PlateTable::parse_csv(const std::string& text, const std::string& name) {
  const std::vector<std::string> base{"alpha_deg", "sigma_Pa", "tau_Pa"};
  const std::vector<std::string> full{"alpha_deg", "sigma_Pa", "tau_Pa", "sigma_err_Pa", "tau_err_Pa"};
  detail::CsvDocument doc = detail::parse_table_csv(
      text, name, [&](const std::vector<std::string>& cells) { return cells == base || cells == full; },
      "'alpha_deg,sigma_Pa,tau_Pa' (optionally ',sigma_err_Pa,tau_err_Pa')");
  const bool errs = doc.header.size() == 5;
  std::vector<PlateRow> rows;
  const double nan = std::nan("");
  for (const auto& r : doc.rows) {
    const auto& v = r.values;
    rows.push_back({v[0], v[1], v[2], errs ? v[3] : nan, errs ? v[4] : nan});
  }
  for (const char* key : {"depth_m", "source"})
    if (!doc.meta.has(key))
      throw InputError(name + ": missing metadata '# " + std::string(key) + ": ...' (required)");
  try {
    return PlateTable(std::move(rows), std::move(doc.meta));
  } catch (const InputError& e) {
    throw InputError(name + ": " + e.what());
  }
}

PlateTable PlateTable::read_csv(const std::string& path) { return parse_csv(read_file(path), path); }

std::string PlateTable::to_csv() const {
  std::ostringstream s;
  for (const auto& kv : impl_->meta.entries()) s << "# " << kv.first << ": " << kv.second << '\n';
  s << (impl_->has_errors ? "alpha_deg,sigma_Pa,tau_Pa,sigma_err_Pa,tau_err_Pa\n" : "alpha_deg,sigma_Pa,tau_Pa\n");
  for (const auto& r : impl_->rows) {
    s << format_double(r.alpha_deg) << ',' << format_double(r.sigma_Pa) << ',' << format_double(r.tau_Pa);
    if (impl_->has_errors) s << ',' << format_double(r.sigma_err_Pa) << ',' << format_double(r.tau_err_Pa);
    s << '\n';
  }
  return s.str();
}

void PlateTable::write_csv(const std::string& path) const {
  const std::string text = to_csv();
  write_file_atomic(path, [&](std::ostream& o) { o << text; });
}

double PlateTable::check_alpha(double alpha) const {
  if (alpha >= 0.0 && alpha <= kPi) return alpha;
  if (alpha > -kAlphaRoundingRad && alpha < 0.0) return 0.0;
  if (alpha > kPi && alpha < kPi + kAlphaRoundingRad) return kPi;
  throw DomainError("plate table asked at alpha = " + format_double(alpha) +
                    " rad; tables cover [0, pi] (0 to 180 degrees)");
}

double PlateTable::sigma(double alpha) const {
  // Steffen never overshoots, so sigma >= 0 between non-negative rows; max() only guards -0.
  const double s = (*impl_->sigma)(check_alpha(alpha));
  return impl_->signed_sigma ? s : std::max(0.0, s);
}
double PlateTable::tau(double alpha) const { return (*impl_->tau)(check_alpha(alpha)); }
double PlateTable::fx(double alpha) const {
  return -sigma(alpha) * std::sin(alpha) + tau(alpha) * std::cos(alpha);
}
double PlateTable::fz(double alpha) const {
  return sigma(alpha) * std::cos(alpha) + tau(alpha) * std::sin(alpha);
}
double PlateTable::mu_eff(double alpha) const {
  const double s = sigma(alpha);
  if (s == 0.0)
    throw DomainError("mu_eff = tau/sigma is undefined at alpha = " + format_double(rad2deg(alpha)) +
                      " deg where sigma = 0");
  return tau(alpha) / s;
}
std::array<double, 2> PlateTable::horizontal_per_depth(double alpha) const {
  const double a = check_alpha(alpha);
  const double s = sigma(a), t = (*impl_->tau)(a);
  const double sa = std::sin(a), ca = std::cos(a);
  return {(-s * sa + t * ca) / impl_->depth, (s * ca + t * sa) / impl_->depth};
}
std::array<double, 2> PlateTable::horizontal_per_depth_derivative(double alpha) const {
  const double a = check_alpha(alpha);
  const double sraw = (*impl_->sigma)(a);
  const bool clamped = !impl_->signed_sigma && sraw < 0.0;
  const double s = clamped ? 0.0 : sraw, ds = clamped ? 0.0 : impl_->sigma->derivative(a);
  const double t = (*impl_->tau)(a), dt = impl_->tau->derivative(a);
  const double sa = std::sin(a), ca = std::cos(a);
  return {(-ds * sa - s * ca + dt * ca - t * sa) / impl_->depth, (ds * ca - s * sa + dt * sa + t * ca) / impl_->depth};
}
double PlateTable::depth() const { return impl_->depth; }
const TableMetadata& PlateTable::metadata() const { return impl_->meta; }
const std::vector<PlateRow>& PlateTable::rows() const { return impl_->rows; }
bool PlateTable::has_errors() const { return impl_->has_errors; }

}  // namespace grft
