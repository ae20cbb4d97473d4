#pragma once
// The 3D laws the gradient and Jacobian tests run every check on, by number, and a wrench as
// one 6-vector (F, M).
#include <Eigen/Core>

#include "grft/body/evaluator.hpp"
#include "grft/media/medium3d.hpp"
#include "test_common.hpp"

namespace grft::test {

inline constexpr int kLaws3D = 4;  // table, li2013, rft3d, generic (the shipped DEM generic table)

inline Medium3D law3d(int which) {
  switch (which) {
    case 0: return PlateTable3D(wedge_table());
    case 1: return Li3D();
    case 2: return Rft3D();
    default: return Generic3D(dem_generic());
  }
}
inline const char* law3d_name(int which) {
  static const char* const names[kLaws3D] = {"table", "li2013", "rft3d", "generic"};
  return names[which];
}

using Vec6 = Eigen::Matrix<double, 6, 1>;
inline Vec6 stack(const Wrench3D& w) {
  Vec6 y;
  y << w.F, w.M;
  return y;
}

}  // namespace grft::test
