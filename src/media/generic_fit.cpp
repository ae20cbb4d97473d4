// Li 2013's Fourier form fitted to a generic table (generic_table.hpp).
#include <gsl/gsl_multifit.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <memory>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/media/generic_table.hpp"
#include "../gsl_support.hpp"

namespace grft {

namespace {
// Least squares y ~ X p with GSL (unit weights): the parameters and (X^T X)^-1.
struct LinearFit {
  Eigen::VectorXd p;
  Eigen::MatrixXd cov;
  double chi2 = 0;
};
LinearFit least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const char* what) {
  detail::gsl_quiet();
  // A grid too coarse for the terms (sin 2 beta = 0 at every node of a 90-degree grid) makes
  // the design singular: refuse it rather than return huge errors.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X);
  const auto& sv = svd.singularValues();
  if (!(sv(sv.size() - 1) > 1e-8 * sv(0)))
    throw InputError(std::string("Li 2013 fit: the table's grid cannot determine the ") + what +
                     " terms (their design matrix is singular); use a finer grid, at least 45-degree steps in beta "
                     "and gamma");
  const std::size_t n = static_cast<std::size_t>(X.rows()), k = static_cast<std::size_t>(X.cols());
  using M = std::unique_ptr<gsl_matrix, void (*)(gsl_matrix*)>;
  using V = std::unique_ptr<gsl_vector, void (*)(gsl_vector*)>;
  M gx(gsl_matrix_alloc(n, k), gsl_matrix_free), gc(gsl_matrix_alloc(k, k), gsl_matrix_free);
  V gy(gsl_vector_alloc(n), gsl_vector_free), gw(gsl_vector_alloc(n), gsl_vector_free),
      gp(gsl_vector_alloc(k), gsl_vector_free);
  std::unique_ptr<gsl_multifit_linear_workspace, void (*)(gsl_multifit_linear_workspace*)> ws(
      gsl_multifit_linear_alloc(n, k), gsl_multifit_linear_free);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < k; ++j) gsl_matrix_set(gx.get(), i, j, X(static_cast<long>(i), static_cast<long>(j)));
    gsl_vector_set(gy.get(), i, y(static_cast<long>(i)));
    gsl_vector_set(gw.get(), i, 1.0);
  }
  LinearFit f;
  detail::gsl_check(gsl_multifit_wlinear(gx.get(), gw.get(), gy.get(), gp.get(), gc.get(), &f.chi2, ws.get()),
                    "Li 2013 fit (gsl_multifit_wlinear)");
  f.p.resize(static_cast<long>(k));
  f.cov.resize(static_cast<long>(k), static_cast<long>(k));
  for (std::size_t j = 0; j < k; ++j) {
    f.p(static_cast<long>(j)) = gsl_vector_get(gp.get(), j);
    for (std::size_t m = 0; m < k; ++m)
      f.cov(static_cast<long>(j), static_cast<long>(m)) = gsl_matrix_get(gc.get(), j, m);
  }
  return f;
}
}  // namespace

Li2013 Li2013Fit::law() const { return Li2013(zeta, coefficients); }

Li2013Fit fit_li2013(const GenericTable& t) {
  std::vector<const GenericRow*> nodes;
  for (const auto& r : t.rows())
    if (independent_node(r)) nodes.push_back(&r);
  const long n = static_cast<long>(nodes.size());
  require(n >= 6, "Li 2013 fit: the table has " + std::to_string(n) + " independent nodes; 5 terms need more");
  Eigen::MatrixXd Xz(n, 5), Xx(n, 4);
  Eigen::VectorXd yz(n), yx(n), ez(n), ex(n);
  const bool errs = t.has_errors();
  for (long i = 0; i < n; ++i) {
    const GenericRow& r = *nodes[static_cast<std::size_t>(i)];
    const double b = deg2rad(r.beta_deg), g = deg2rad(r.gamma_deg);
    Xz.row(i) << 1.0, std::cos(2 * b), std::sin(2 * b + g), std::sin(g), std::sin(g - 2 * b);
    Xx.row(i) << std::cos(2 * b + g), std::cos(g), std::cos(g - 2 * b), std::sin(2 * b);
    yz(i) = r.alpha_z;
    yx(i) = r.alpha_x;
    ez(i) = errs ? r.alpha_z_err : 1.0;
    ex(i) = errs ? r.alpha_x_err : 1.0;
  }
  const LinearFit fz = least_squares(Xz, yz, "alpha_z"), fx = least_squares(Xx, yx, "alpha_x");
  Li2013Fit out;
  out.nodes = static_cast<std::size_t>(n);
  out.rms_z = std::sqrt((Xz * fz.p - yz).squaredNorm() / static_cast<double>(n));
  out.rms_x = std::sqrt((Xx * fx.p - yx).squaredNorm() / static_cast<double>(n));
  // chi^2 with the table's errors (a diagnostic of the form's adequacy; the fit itself is
  // unweighted), and the parameters' covariance from the residual scatter, which holds the
  // form's misfit as well as the noise.
  // A node given a zero error (allowed in a table) leaves chi^2 undefined.
  const bool chi2 = errs && ez.minCoeff() > 0.0 && ex.minCoeff() > 0.0;
  out.chi2_dof =
      chi2 ? ((Xz * fz.p - yz).cwiseQuotient(ez).squaredNorm() + (Xx * fx.p - yx).cwiseQuotient(ex).squaredNorm()) /
                 static_cast<double>(2 * n - 9)
           : std::nan("");
  const Eigen::MatrixXd cz = fz.cov * ((Xz * fz.p - yz).squaredNorm() / static_cast<double>(n - 5));
  const Eigen::MatrixXd cx = fx.cov * ((Xx * fx.p - yx).squaredNorm() / static_cast<double>(n - 4));
  // zeta = alpha_z(0, pi/2) = A00 + A10 + B11 + B01 + B-11.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(5);
  const double zeta = fz.p.sum();
  require(zeta > 0.0, "Li 2013 fit: the fitted alpha_z(0, 90 deg) is " + std::to_string(zeta) +
                          " N/m^3, not positive: the table is not a medium Li's form can normalise");
  out.zeta = zeta;
  out.zeta_err = std::sqrt(ones.dot(cz * ones));
  // c = p / zeta; dc_i/dp_j = delta_ij / zeta - p_i / zeta^2 (z terms; zeta depends on them
  // only). The x terms: dc_i/dp_i = 1 / zeta, dc_i/dp_z = -p_i / zeta^2 (independent fits).
  Eigen::VectorXd c(9), e(9);
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd J = -fz.p(i) / (zeta * zeta) * ones;
    J(i) += 1.0 / zeta;
    c(i) = fz.p(i) / zeta;
    e(i) = std::sqrt(J.dot(cz * J));
  }
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd Jz = -fx.p(i) / (zeta * zeta) * ones;
    c(5 + i) = fx.p(i) / zeta;
    e(5 + i) = std::sqrt(Jz.dot(cz * Jz) + cx(i, i) / (zeta * zeta));
  }
  out.coefficients = {c(0), c(1), c(2), c(3), c(4), c(5), c(6), c(7), c(8)};
  out.errors = {e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8)};
  // Universality, in units of the table's own zeta.
  out.zeta_table = t.alpha(0.0, kPi / 2)[1];
  if (!(out.zeta_table > 0.0)) {
    out.shape_rms_published = out.shape_rms_fit = std::nan("");
    return out;
  }
  const Li2013 published(1.0);
  double d_pub = 0.0, d_fit = 0.0;
  for (long i = 0; i < n; ++i) {
    const GenericRow& r = *nodes[static_cast<std::size_t>(i)];
    const auto p = published.generic(deg2rad(r.beta_deg), deg2rad(r.gamma_deg));
    const double x = r.alpha_x / out.zeta_table, z = r.alpha_z / out.zeta_table;
    d_pub += (x - p[0]) * (x - p[0]) + (z - p[1]) * (z - p[1]);
    const double rx = (Xx.row(i).dot(fx.p) - r.alpha_x) / out.zeta_table,
                 rz = (Xz.row(i).dot(fz.p) - r.alpha_z) / out.zeta_table;
    d_fit += rx * rx + rz * rz;
  }
  out.shape_rms_published = std::sqrt(d_pub / (2.0 * static_cast<double>(n)));
  out.shape_rms_fit = std::sqrt(d_fit / (2.0 * static_cast<double>(n)));
  return out;
}

}  // namespace grft
