#pragma once
/// \file plane/reference2d.hpp
/// An independent reference for the 2D engine: the same force integral taken over the exact
/// outline (segments and elliptic arcs) by GSL adaptive quadrature (QAG, 61-point Gauss-Kronrod),
/// with each piece split where it crosses the free surface and where its normal turns from
/// trailing to leading (roots found by GSL's Brent solver). Slow; for tests, studies and the
/// CLI's --reference, never for the hot path.
#include "grft/plane/integrate2d.hpp"

namespace grft {

struct QuadratureOptions {
  double rel_tol = 1e-10;  ///< relative tolerance per integral
  double abs_tol = 0.0;    ///< absolute tolerance (N) per integral
  std::size_t limit = 2000;  ///< subintervals per integral
  int scan_points = 256;     ///< samples per piece used to bracket the split points
};

/// The force and torque on the exact outline. Same conventions and leading rule as
/// integrate(). Throws NumericalError if GSL cannot reach the tolerance.
Wrench2D integrate_reference(const Medium2D& medium, const CrossSection& section, const Placement2D& where,
                             const Options2D& opt = {}, const QuadratureOptions& q = {});

}  // namespace grft
