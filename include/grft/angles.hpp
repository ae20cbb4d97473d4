#pragma once
/// \file angles.hpp
/// Angle helpers. grft works in radians inside; degrees appear only in files and on the CLI.

namespace grft {

inline constexpr double kPi = 3.14159265358979323846264338327950288;

constexpr double deg2rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad2deg(double rad) { return rad * (180.0 / kPi); }

}  // namespace grft
