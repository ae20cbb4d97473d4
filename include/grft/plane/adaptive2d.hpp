#pragma once
/// \file plane/adaptive2d.hpp
/// An error target as an input: the cheapest resolution whose estimated discretisation error
/// is below a relative tolerance, by successive refinement.
#include "grft/plane/integrate2d.hpp"

namespace grft {

struct AdaptiveResult2D {
  Wrench2D wrench;        ///< at the chosen resolution
  int segments = 0;       ///< segments per turn used (0: polygonal, exact at any resolution)
  double error_estimate = 0;  ///< estimated relative error of |F| (see below)
  bool converged = false; ///< false if max_segments was reached first
};

/// Doubles the resolution from 16 segments per turn. With three successive results F_N, F_2N,
/// F_4N and changes d1 = |F_2N - F_N|, d2 = |F_4N - F_2N|, it accepts F_4N once
/// d2 / |F_4N| <= rel_tol and d1 / d2 >= 2, or d2 <= 1e-12 |F_4N| (the asymptotic regime, or
/// converged to rounding; one small change alone is
/// not trusted, since coarse polygons converge irregularly). The estimate is d2 / |F_4N|: for
/// a ratio r >= 2 the remaining error is about d2 / (r - 1) <= d2 (a test checks that the
/// estimate bounds the true error on the primitives). Polygonal sections are exact: one evaluation, estimate 0.
/// The torque is returned at the same resolution; its error is not part of the estimate.
AdaptiveResult2D integrate_to_tolerance(const Medium2D& medium, const CrossSection& section, const Placement2D& where,
                                        double rel_tol, const Options2D& opt = {}, int max_segments = 1 << 20);

}  // namespace grft
