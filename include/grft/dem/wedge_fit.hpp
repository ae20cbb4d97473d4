#pragma once
/// \file dem/wedge_fit.hpp
/// Fits the wedge model's two free parameters to DEM results, as the paper does (Fig. 5c, e):
/// c of W = c sin(alpha) to the up-flow weights W(alpha), and alpha_vp to sigma(alpha), with
/// mu_eff(alpha) = tau/sigma taken from the same DEM table, psi-bar = 44 deg and gamma = 13 deg.
#include <string>
#include <vector>

#include "grft/media/plate_table.hpp"
#include "grft/media/wedge_model.hpp"

namespace grft::dem {

struct FlowRow {
  double alpha_deg, weight_N, psi_deg;
};
/// Reads the `<table>.flow.csv` that plate_sweep writes.
std::vector<FlowRow> read_flow_csv(const std::string& path);

struct WedgeFit {
  double c_N, c_err;            ///< N, one standard error
  double alpha_vp, alpha_vp_err; ///< rad
  double sigma_rms, weight_rms;  ///< Pa, N
  int iterations;
  WedgeParameters parameters;    ///< the full fitted set (with the fixed psi-bar, gamma, sizes)
};

/// Joint least squares (GSL multifit_nlinear, trust region with Levenberg-Marquardt) of the
/// residuals (sigma_model - sigma_dem) / rms(sigma_dem) at every row with 0 < alpha < 180 and
/// (c sin alpha - W) / rms(W) at every flow row; parameters where the model is invalid get a
/// large residual. Errors from the covariance scaled by the residual variance.
WedgeFit fit_wedge(const PlateTable& dem, const std::vector<FlowRow>& flow, double flow_angle_deg = 44.0,
                   double repose_angle_deg = 13.0);

}  // namespace grft::dem
