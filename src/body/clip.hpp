#pragma once
/// \file body/clip.hpp (internal)
/// An element cut by the free surface, exactly and branch-free, on the evaluator's arrays: the
/// one formula the evaluator's band pass (T = double) and its Jacobian kernel (T a dual number,
/// pose_jacobian.cpp) share.
#include <cstddef>

#include "grft/body/surface.hpp"
#include "grft/media/medium3d.hpp"  // GRFT_ALWAYS_INLINE

namespace grft::detail {

// Multiplications, not divisions by constants (GCC keeps a division without -ffast-math).
inline constexpr double kThird = 1.0 / 3.0, kTwelfth = 1.0 / 12.0;

// The vertex arrays, read before the loop (pointers loaded from the Surface inside it would
// be reloaded every iteration, and GCC would not vectorise).
struct VertexArrays {
  const double *x[3], *y[3], *z[3];
  explicit VertexArrays(const Surface& S) {
    for (int k = 0; k < 3; ++k) x[k] = S.vertex_x(k), y[k] = S.vertex_y(k), z[k] = S.vertex_z(k);
  }
};

GRFT_ALWAYS_INLINE double value_of(double x) { return x; }

// Element i cut (or not) by the free surface: I = int max(d, 0) dA and the body-frame first
// moment G = int y max(d, 0) dA about the body origin, with d linear over the triangle (zc = h -
// p_z, (z0, z1, z2) = z in the body frame). The whole triangle: I = A sum d_k / 3, G = A/12
// (sum y_k d_k + sum y_k sum d_k). One wet vertex a: the wet part is the corner triangle (a, a +
// t_b (b - a), a + t_c (c - a)), t = d_a / (d_a - d), of area A t_b t_c and depths (d_a, 0, 0);
// one dry vertex: the whole minus that corner at the dry vertex. The corner vertex is picked
// arithmetically (odd_k = 1 for it, 0 for the others), so no lane branches. cut = 1 when the
// surface crosses the element. T: double, or a dual number whose value decides the cases
// (value_of: the value of a T).
template <class T>
struct ClipIntegralsT {
  T I, G[3];
  double cut, wet;  // wet = 1 when some vertex is submerged (d >= 0)
};

// The core on the element's vertices P (body frame; double, or duals for shape derivatives) and
// area A (the same type, or double).
template <class T, class PT, class AT>
GRFT_ALWAYS_INLINE ClipIntegralsT<T> clip_integrals_at(const PT (&P)[3][3], const AT& A, const T& z0, const T& z1,
                                                       const T& z2, const T& zc) {
  double s[3];
  T d[3];
  for (int k = 0; k < 3; ++k) {
    d[k] = zc - (z0 * P[k][0] + z1 * P[k][1] + z2 * P[k][2]);
    s[k] = value_of(d[k]) >= 0.0 ? 1.0 : 0.0;
  }
  const double wet = s[0] + s[1] + s[2];
  const double w1 = wet == 1.0 ? 1.0 : 0.0, w2 = wet == 2.0 ? 1.0 : 0.0, w3 = wet == 3.0 ? 1.0 : 0.0;
  double odd[3];
  for (int k = 0; k < 3; ++k) odd[k] = w1 * s[k] + w2 * (1.0 - s[k]);
  const T sd = d[0] + d[1] + d[2];
  const T da = odd[0] * d[0] + odd[1] * d[1] + odd[2] * d[2];
  const T db = odd[0] * d[1] + odd[1] * d[2] + odd[2] * d[0];
  const T dc = odd[0] * d[2] + odd[1] * d[0] + odd[2] * d[1];
  const double corner = w1 + w2;
  // d_a and d_b (d_c) have opposite wetness, so the differences are nonzero at a corner.
  const T eb = corner > 0.0 ? T(da - db) : T(1.0), ec = corner > 0.0 ? T(da - dc) : T(1.0);
  const T tb = da / eb, tc = da / ec;
  const T Ac = A * tb * tc, Ic = Ac * da * kThird;
  const double kw = w3 + w2, kc = w1 - w2;  // I = (w3 + w2) I_whole + (w1 - w2) I_corner
  ClipIntegralsT<T> r;
  r.I = kw * (A * sd * kThird) + kc * Ic;
  for (int c = 0; c < 3; ++c) {
    const PT Pa = odd[0] * P[0][c] + odd[1] * P[1][c] + odd[2] * P[2][c];
    const PT Pb = odd[0] * P[1][c] + odd[1] * P[2][c] + odd[2] * P[0][c];
    const PT Pc = odd[0] * P[2][c] + odd[1] * P[0][c] + odd[2] * P[1][c];
    const T Gw = A * kTwelfth * (P[0][c] * d[0] + P[1][c] * d[1] + P[2][c] * d[2] + (P[0][c] + P[1][c] + P[2][c]) * sd);
    const T Gc = Ac * da * kTwelfth * (4.0 * Pa + tb * (Pb - Pa) + tc * (Pc - Pa));
    r.G[c] = kw * Gw + kc * Gc;
  }
  r.cut = corner;
  r.wet = wet > 0.0 ? 1.0 : 0.0;
  return r;
}

// Element i of the evaluator's arrays.
template <class T>
GRFT_ALWAYS_INLINE ClipIntegralsT<T> clip_integrals(const VertexArrays& V, double A, const T& z0, const T& z1,
                                                    const T& z2, const T& zc, std::size_t i) {
  const double P[3][3] = {{V.x[0][i], V.y[0][i], V.z[0][i]}, {V.x[1][i], V.y[1][i], V.z[1][i]},
                          {V.x[2][i], V.y[2][i], V.z[2][i]}};
  return clip_integrals_at(P, A, z0, z1, z2, zc);
}

}  // namespace grft::detail
