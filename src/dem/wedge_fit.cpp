#include "grft/dem/wedge_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <sstream>

#include "../gsl_support.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/media/wedge_model.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp

struct FitData {
  const PlateTable* table;
  const std::vector<FlowRow>* flow;
  MuEffFunction mu;
  WedgeParameters base;
  std::vector<double> alpha, sigma;
  double s_sigma, s_w;
};

int residuals(const gsl_vector* x, void* p, gsl_vector* f) {
  auto* d = static_cast<FitData*>(p);
  WedgeParameters wp = d->base;
  wp.c_N = gsl_vector_get(x, 0);
  wp.alpha_vp = gsl_vector_get(x, 1);
  std::size_t k = 0;
  bool ok = wp.c_N > 0 && wp.alpha_vp > 0 && wp.alpha_vp < kPi;
  std::unique_ptr<WedgeModel> m;
  if (ok) {
    try {
      m = std::make_unique<WedgeModel>(wp, d->mu);
    } catch (const Error&) {
      ok = false;
    }
  }
  for (std::size_t i = 0; i < d->alpha.size(); ++i) {
    double r = 1e3;  // invalid model: a large residual keeps the trust region away
    if (ok && m->valid_at(d->alpha[i])) r = (m->sigma(d->alpha[i]) - d->sigma[i]) / d->s_sigma;
    gsl_vector_set(f, k++, r);
  }
  for (const auto& w : *d->flow)
    gsl_vector_set(f, k++, (wp.c_N * std::sin(w.alpha_deg * kPi / 180) - w.weight_N) / d->s_w);
  return GSL_SUCCESS;
}
}  // namespace

std::vector<FlowRow> read_flow_csv(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::vector<FlowRow> rows;
  int ln = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!header) {
      require(t.rfind("alpha_deg,W_N,psi_deg", 0) == 0,
              path + ":" + std::to_string(ln) + ": expected the header 'alpha_deg,W_N,psi_deg,...'");
      header = true;
      continue;
    }
    std::stringstream ls(t);
    std::string c;
    double v[3];
    for (double& x : v) {
      require(static_cast<bool>(std::getline(ls, c, ',')) && parse_double(trim(c), x) && std::isfinite(x),
              path + ":" + std::to_string(ln) + ": expected numbers alpha_deg, W_N, psi_deg");
    }
    rows.push_back({v[0], v[1], v[2]});
  }
  require(rows.size() >= 3, path + ": need at least 3 flow rows");
  return rows;
}

WedgeFit fit_wedge(const PlateTable& dem, const std::vector<FlowRow>& flow, double flow_angle_deg,
                   double repose_angle_deg) {
  detail::gsl_quiet();
  FitData d;
  d.table = &dem;
  d.flow = &flow;
  d.mu = mu_eff_from_table(dem);
  d.base = WedgeParameters::ding2011();
  d.base.flow_angle = flow_angle_deg * kPi / 180;
  d.base.repose_angle = repose_angle_deg * kPi / 180;
  d.base.depth_m = dem.depth();
  if (dem.metadata().has("plate_length_m")) parse_double(dem.metadata().get("plate_length_m"), d.base.plate_length_m);
  if (dem.metadata().has("plate_width_m")) parse_double(dem.metadata().get("plate_width_m"), d.base.plate_width_m);
  double ss = 0, sw = 0;
  for (const auto& r : dem.rows())
    if (r.alpha_deg > 0 && r.alpha_deg < 180) {
      d.alpha.push_back(r.alpha_deg * kPi / 180);
      d.sigma.push_back(r.sigma_Pa);
      ss += r.sigma_Pa * r.sigma_Pa;
    }
  for (const auto& w : flow) sw += w.weight_N * w.weight_N;
  require(d.alpha.size() >= 2 && ss > 0 && sw > 0, "wedge fit: need non-zero sigma and W data");
  d.s_sigma = std::sqrt(ss / double(d.alpha.size()));
  d.s_w = std::sqrt(sw / double(flow.size()));
  const std::size_t n = d.alpha.size() + flow.size(), p = 2;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = nullptr;  // finite-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &d;
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, p);
  // Start: c from W alone (linear least squares), alpha_vp at the paper's 97 degrees.
  double num = 0, den = 0;
  for (const auto& f : flow) {
    const double s = std::sin(f.alpha_deg * kPi / 180);
    num += s * f.weight_N;
    den += s * s;
  }
  double x0[2] = {den > 0 ? num / den : 5.7, 97.0 * kPi / 180};
  gsl_vector_view xv = gsl_vector_view_array(x0, 2);
  gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  int info = 0;
  const int st = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w);
  if (st != GSL_SUCCESS && st != GSL_EMAXITER) {
    gsl_multifit_nlinear_free(w);
    detail::gsl_check(st, "wedge fit: gsl_multifit_nlinear_driver");
  }
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  double chisq;
  gsl_blas_ddot(f, f, &chisq);
  const double scale = std::sqrt(chisq / std::max<double>(1.0, static_cast<double>(n - p)));
  WedgeFit out;
  out.c_N = gsl_vector_get(x, 0);
  out.alpha_vp = gsl_vector_get(x, 1);
  out.c_err = scale * std::sqrt(gsl_matrix_get(cov, 0, 0));
  out.alpha_vp_err = scale * std::sqrt(gsl_matrix_get(cov, 1, 1));
  double rs = 0, rw = 0;
  for (std::size_t i = 0; i < d.alpha.size(); ++i) rs += std::pow(gsl_vector_get(f, i) * d.s_sigma, 2);
  for (std::size_t i = 0; i < flow.size(); ++i) rw += std::pow(gsl_vector_get(f, d.alpha.size() + i) * d.s_w, 2);
  out.sigma_rms = std::sqrt(rs / double(d.alpha.size()));
  out.weight_rms = std::sqrt(rw / double(flow.size()));
  out.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  out.parameters = d.base;
  out.parameters.c_N = out.c_N;
  out.parameters.alpha_vp = out.alpha_vp;
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return out;
}

}  // namespace grft::dem
