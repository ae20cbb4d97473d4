#pragma once
/// \file media/leading.hpp
/// The one tolerance of the leading test, shared by the 2D engine and the 3D laws.
#include <limits>

namespace grft {

/// An element is leading when its outward normal n satisfies n . v_hat > kGrazingTolerance
/// (strict rule: plate tables, Li 2013) or n . v_hat >= -kGrazingTolerance (inclusive rule:
/// 3D-RFT). Elements exactly parallel to the motion (the top and bottom of a square rod) do not
/// count under the strict rule, following the seed paper ("surfaces parallel to the direction of
/// motion contribute little"); the small tolerance keeps rounding noise in an exact axis-aligned
/// face (|n_x| ~ 1e-17) from switching it. See docs/model.md.
inline constexpr double kGrazingTolerance = 64 * std::numeric_limits<double>::epsilon();

/// The ranges of the two options of the leading faces' weight, the one test every engine and
/// front end applies (false for NaN): a lead ramp's width w in [0, 1) (0: the law's own rule),
/// and an underside weight in (0, 1] (1: the plain sum).
inline bool valid_lead_ramp(double w) { return w >= 0.0 && w < 1.0; }
inline bool valid_underside_weight(double w) { return w > 0.0 && w <= 1.0; }

}  // namespace grft
