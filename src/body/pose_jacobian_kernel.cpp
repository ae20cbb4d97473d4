// Evaluator::jacobian: the wrench and its derivatives with respect to the pose, the twist and
// (with the vertex block) the mesh's vertices, by forward-mode dual numbers (dual.hpp) through
// the evaluator's own per-element arithmetic:
// the same leading rule and ramp, the same normal slack, the laws' stress() templates on their
// resampled tables, the same load and lever (the exact free-surface clip, clip.hpp). So the
// value is evaluate()'s (to rounding; for a body translating without turning evaluate() takes
// the motion-frame form of the same law, which differs by the laws' resampling error), and the
// derivatives are those of that arithmetic: exact within each table cell, one-sided where a
// piecewise-linear lookup changes cell or an element changes its leading state.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "clip.hpp"
#include "dual.hpp"
#include "pose_jacobian.hpp"

namespace grft {

namespace {
// The sums' tangents (pose_jacobian.hpp): 0-2 p_WB, 3-5 theta, then v_WB and w_WB.
constexpr int kSlots = detail::kJacobianSlots, kP = 0, kTheta = 3;
// The law's tangents: the normal turning about world axis j (0-2: n' = e_j x n) and the
// centroid's velocity moving along e_j (3-5: v_hat' = (e_j - v_hat v_hat_j) / |u|); the law
// reads (n, v_hat) only, so 6 tangents give all 12 by the chain rule.
constexpr int kLawSlots = 6;
using L6 = detail::Dual<kLawSlots>;
}  // namespace

// The dual forms of the laws' lookups: the hot path's own tables (value as for double) with
// the slope of the interval the value was read from; and the 3D-RFT's polynomials with their
// gradients in double (one pass, not a dual product per term).
namespace detail {
template <>
GRFT_ALWAYS_INLINE L6 sqrt0<L6>(const L6& x) {
  return sqrt_dual(x);
}
}  // namespace detail

namespace {
GRFT_ALWAYS_INLINE L6 with_slope(double value, double slope, const L6& x) {
  L6 r(value);
  for (int k = 0; k < kLawSlots; ++k) r.d[k] = slope * x.d[k];
  return r;
}
// A float-pair table read as TreersFractions::lookup does (the same interval), with its slope
// per unit t.
struct Lookup {
  double value, slope;
};
GRFT_ALWAYS_INLINE Lookup pair_lookup(const std::uint64_t* w, double t, std::int64_t last) {
  const detail::Interval v = detail::interval(t, last);
  const TreersFractions::Ends e = TreersFractions::ends(w[v.i]);
  return {e.lo + v.f * (e.hi - e.lo), e.hi - e.lo};
}
}  // namespace

template <>
GRFT_ALWAYS_INLINE PlateTable3D::Pair<L6> PlateTable3D::at_diamond<L6>(const L6& p) const {
  const detail::Interval v = detail::interval(p.v * scale_, last_);  // as the double form
  return {with_slope(kf_[v.i] + v.f * dkf_[v.i], dkf_[v.i] * scale_, p),
          with_slope(kz_[v.i] + v.f * dkz_[v.i], dkz_[v.i] * scale_, p)};
}

template <>
GRFT_ALWAYS_INLINE L6 TreersFractions::f1_odd<L6>(const L6& s) const {
  const double c = std::min(std::max(s.v, -1.0), 1.0);
  const Lookup l = pair_lookup(p1_.data(), (c + 1.0) * grid_last_, last1_);
  return with_slope(l.value, c == s.v ? l.slope * grid_last_ : 0.0, s);
}

template <>
GRFT_ALWAYS_INLINE L6 TreersFractions::f23_at<L6>(const L6& x) const {
  const double c = std::min(std::max(x.v, 0.0), 1.0);
  const Lookup l = pair_lookup(p23_.data(), c * grid_last_, last23_);
  return with_slope(l.value, c == x.v ? l.slope * grid_last_ : 0.0, x);
}

template <>
GRFT_ALWAYS_INLINE Generic3D::Pair<L6> Generic3D::at_diamond<L6>(const L6& pb, const L6& pg) const {
  const Cell k = cell(pb.v, pg.v);  // as the double form, with the twist term's slopes
  const std::uint64_t* q = cell_.data();
  using E = TreersFractions::Ends;
  const E x0 = TreersFractions::ends(q[k.c]), x1 = TreersFractions::ends(q[k.c + 1]);
  const E z0 = TreersFractions::ends(q[k.c + 2]), z1 = TreersFractions::ends(q[k.c + 3]);
  Pair<L6> r{L6(x0.lo + k.fb * x0.hi + k.fg * x1.lo + k.w * x1.hi),
             L6(z0.lo + k.fb * z0.hi + k.fg * z1.lo + k.w * z1.hi)};
  const double xb = half_ * (x0.hi + k.wb * x1.hi), xg = half_ * (x1.lo + k.wg * x1.hi);
  const double zb = half_ * (z0.hi + k.wb * z1.hi), zg = half_ * (z1.lo + k.wg * z1.hi);
  for (int j = 0; j < kLawSlots; ++j) {
    r.x.d[j] = xb * pb.d[j] + xg * pg.d[j];
    r.z.d[j] = zb * pb.d[j] + zg * pg.d[j];
  }
  return r;
}

namespace {
// The 3D-RFT's 20-term basis in (x1, x2, x3) and its gradient, row Row (kRft3dCoefficients).
template <int Row>
GRFT_ALWAYS_INLINE L6 rft_poly(const L6& X1, const L6& X2, const L6& X3) {
  constexpr const double* k = kRft3dCoefficients[Row];
  const double x1 = X1.v, x2 = X2.v, x3 = X3.v;
  const double x11 = x1 * x1, x22 = x2 * x2, x33 = x3 * x3;
  const double s0 = k[0] + k[1] * x1 + k[2] * x2 + k[3] * x3 + k[4] * x11;
  const double s1 = k[5] * x22 + k[6] * x33 + k[7] * (x1 * x2) + k[8] * (x2 * x3) + k[9] * (x3 * x1);
  const double s2 =
      k[10] * (x11 * x1) + k[11] * (x22 * x2) + k[12] * (x33 * x3) + k[13] * (x1 * x22) + k[14] * (x2 * x11);
  const double s3 =
      k[15] * (x2 * x33) + k[16] * (x3 * x22) + k[17] * (x3 * x11) + k[18] * (x1 * x33) + k[19] * (x1 * x2 * x3);
  const double g1 = k[1] + 2 * k[4] * x1 + k[7] * x2 + k[9] * x3 + 3 * k[10] * x11 + k[13] * x22 +
                    2 * k[14] * (x1 * x2) + 2 * k[17] * (x1 * x3) + k[18] * x33 + k[19] * (x2 * x3);
  const double g2 = k[2] + 2 * k[5] * x2 + k[7] * x1 + k[8] * x3 + 3 * k[11] * x22 + 2 * k[13] * (x1 * x2) +
                    k[14] * x11 + k[15] * x33 + 2 * k[16] * (x2 * x3) + k[19] * (x1 * x3);
  const double g3 = k[3] + 2 * k[6] * x3 + k[8] * x2 + k[9] * x1 + 3 * k[12] * x33 + 2 * k[15] * (x2 * x3) +
                    k[16] * x22 + k[17] * x11 + 2 * k[18] * (x1 * x3) + k[19] * (x1 * x2);
  L6 r((s0 + s1) + (s2 + s3));
  for (int j = 0; j < kLawSlots; ++j) r.d[j] = g1 * X1.d[j] + g2 * X2.d[j] + g3 * X3.d[j];
  return r;
}
}  // namespace

template <>
GRFT_ALWAYS_INLINE L6 Rft3D::poly20<0, L6>(const L6& x1, const L6& x2, const L6& x3) {
  return rft_poly<0>(x1, x2, x3);
}
template <>
GRFT_ALWAYS_INLINE L6 Rft3D::poly20<1, L6>(const L6& x1, const L6& x2, const L6& x3) {
  return rft_poly<1>(x1, x2, x3);
}
template <>
GRFT_ALWAYS_INLINE L6 Rft3D::poly20<2, L6>(const L6& x1, const L6& x2, const L6& x3) {
  return rft_poly<2>(x1, x2, x3);
}

namespace {

// The load's tangents: zc = h - p_z and the body-frame up z_B = R^T z depend on the state
// through p_z and the turns about world x and y only (z_B turns by -R^T (theta x z), so
// d z_B / d theta_j = R^T (z x e_j): (R_1., -R_0., 0)): 3 tangents, (p_z, theta_x, theta_y).
using L3 = detail::Dual<3>;
// With shape derivatives, near the surface: the element's 9 vertex coordinates (3 + 3 k + a:
// vertex k, coordinate a) after those 3.
using L12 = detail::Dual<12>;

GRFT_ALWAYS_INLINE void cross3(const double* a, const double* b, double* r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}
// r = R a, R row-major.
GRFT_ALWAYS_INLINE void rotate(const double* R, const double* a, double* r) {
  for (int k = 0; k < 3; ++k) r[k] = R[3 * k] * a[0] + R[3 * k + 1] * a[1] + R[3 * k + 2] * a[2];
}

// What the elements of one call share.
struct Context {
  const Surface& S;
  const detail::JacobianFrame& f;
  detail::VertexArrays VA;
  L3 zB[3], zc;
  double Pq[3];      // p - q (the torque about a fixed point)
  Context(const Surface& s, const detail::JacobianFrame& fr) : S(s), f(fr), VA(s), zc(fr.h - fr.p[2]) {
    for (int k = 0; k < 3; ++k) {
      zB[k] = L3(f.R[6 + k]);
      zB[k].d[1] = f.R[3 + k];  // theta_x
      zB[k].d[2] = -f.R[k];     // theta_y
      Pq[k] = f.p[k] - f.q[k];
    }
    zc.d[0] = -1.0;
  }
};

// One element in double: its lever from the body origin r = R c_B, depth, unit velocity, world
// normal (n_z as the law sees it: +0 on a vertical face) and leading weight.
struct Element {
  std::size_t i;
  double r[3], d, v[3], is, n[3], nz, shift, lead;
  bool vertical;
};

// The evaluator's tests, in its order: false for an element that carries no force (dry, at
// rest (counted), not leading).
template <class Law>
GRFT_ALWAYS_INLINE bool element_state(const Context& c, const LeadWeight& lw, std::size_t i, Element& e,
                                      detail::JacobianSums& counts) {
  const Surface& S = c.S;
  const detail::JacobianFrame& f = c.f;
  const double a[3] = {S.cx()[i], S.cy()[i], S.cz()[i]};
  rotate(f.R, a, e.r);
  e.d = f.h - (e.r[2] + f.p[2]);
  if (!(e.d > -S.radius()[i])) return false;  // dry
  double u[3];  // the centroid's velocity v + w x r (as sweep())
  cross3(f.w, e.r, u);
  for (int k = 0; k < 3; ++k) u[k] += f.v[k];
  const double sp2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  if (!(sp2 > f.floor2)) {
    ++counts.slow;
    return false;
  }
  e.is = 1.0 / std::sqrt(sp2);
  for (int k = 0; k < 3; ++k) e.v[k] = u[k] * e.is;
  const double b[3] = {S.nx()[i], S.ny()[i], S.nz()[i]};
  rotate(f.R, b, e.n);
  const double tau = S.slack()[i];
  e.vertical = std::abs(e.n[2]) <= std::max(tau, kVerticalTolerance);
  e.nz = e.vertical ? 0.0 : e.n[2];
  e.shift = Law::inclusive ? tau : -tau;
  e.lead = lw(e.n[0] * e.v[0] + e.n[1] * e.v[1] + e.nz * e.v[2] + e.shift);
  e.i = i;
  return e.lead > 0.0;
}

// The load w = int max(d, 0) dA and the body-frame lever l_B = int y max(d, 0) dA, exactly (the
// whole element below the band, else its wet part), with their derivatives in (p_z, theta_x,
// theta_y); false if no vertex is wet.
struct Load {
  double w, dw[3], l[3], dl[3][3], cut;
};
GRFT_ALWAYS_INLINE bool element_load(const Context& c, const Element& e, Load& L) {
  const Surface& S = c.S;
  const std::size_t i = e.i;
  L.cut = 0.0;
  if (e.d < S.radius()[i]) {
    const detail::ClipIntegralsT<L3> ci = detail::clip_integrals(c.VA, S.area()[i], c.zB[0], c.zB[1], c.zB[2], c.zc, i);
    if (!(ci.wet > 0.0)) return false;
    L.w = ci.I.v;
    for (int t = 0; t < 3; ++t) L.dw[t] = ci.I.d[t];
    for (int k = 0; k < 3; ++k) {
      L.l[k] = ci.G[k].v;
      for (int t = 0; t < 3; ++t) L.dl[k][t] = ci.G[k].d[t];
    }
    L.cut = ci.cut;
    return true;
  }
  const double Ai = S.area()[i], a[3] = {S.cx()[i], S.cy()[i], S.cz()[i]};
  const double zb[3] = {c.zB[0].v, c.zB[1].v, c.zB[2].v};
  const double J[3][3] = {{S.jxx()[i], S.jxy()[i], S.jzx()[i]},
                          {S.jxy()[i], S.jyy()[i], S.jyz()[i]},
                          {S.jzx()[i], S.jyz()[i], S.jzz()[i]}};
  L.w = Ai * (c.zc.v - (zb[0] * a[0] + zb[1] * a[1] + zb[2] * a[2]));
  L.dw[0] = -Ai;
  double dzB[2][3];  // d z_B / d theta_x, d theta_y
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) dzB[t][k] = c.zB[k].d[1 + t];
  for (int t = 0; t < 2; ++t) L.dw[1 + t] = -Ai * (dzB[t][0] * a[0] + dzB[t][1] * a[1] + dzB[t][2] * a[2]);
  for (int k = 0; k < 3; ++k) {
    L.l[k] = L.w * a[k] - (J[k][0] * zb[0] + J[k][1] * zb[1] + J[k][2] * zb[2]);
    L.dl[k][0] = L.dw[0] * a[k];
    for (int t = 0; t < 2; ++t)
      L.dl[k][1 + t] = L.dw[1 + t] * a[k] - (J[k][0] * dzB[t][0] + J[k][1] * dzB[t][1] + J[k][2] * dzB[t][2]);
  }
  return true;
}

// The element's stress k (weighted by the lead and underside weights) on the law's 6 tangents,
// n' = e_j x n (a vertical face keeps n_z = +0 with no derivative, as evaluate()) and v_hat' =
// (e_j - v_hat v_hat_j) / |u|; then its 9 derivatives in (theta, v, w) by the chain rule: u' =
// w x (e_j x r) (theta), e_j (v), e_j x r (w). K[c][slot - 3].
struct Stress {
  L6 kw[3];
  double kv[3], K[3][9];
};
template <class Law>
GRFT_ALWAYS_INLINE void element_stress(const Law& law, const Context& c, const Element& e, const LeadWeight& lw,
                                       Stress& s) {
  const double nx = e.n[0], ny = e.n[1], nz0 = e.n[2];
  L6 n6[3] = {L6(nx), L6(ny), L6(e.nz)}, v6[3] = {L6(e.v[0]), L6(e.v[1]), L6(e.v[2])};
  n6[1].d[0] = -nz0, n6[2].d[0] = ny;
  n6[0].d[1] = nz0, n6[2].d[1] = -nx;
  n6[0].d[2] = -ny, n6[1].d[2] = nx;
  if (e.vertical) n6[2] = L6(0.0);
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 3; ++j) v6[a].d[3 + j] = ((a == j ? 1.0 : 0.0) - e.v[a] * e.v[j]) * e.is;
  const Stress3T<L6> k6 = law.stress(n6[0], n6[1], n6[2], v6[0], v6[1], v6[2]);
  // On the ramp the weight is c + s (n . v_hat + shift), else the rule's constant.
  L6 weight(e.lead);
  if (c.f.ramp > 0.0 && e.lead < 1.0) weight = lw.c + lw.s * (n6[0] * v6[0] + n6[1] * v6[1] + n6[2] * v6[2] + e.shift);
  if (e.nz < 0.0) weight *= c.f.under;
  s.kw[0] = weight * k6.x;
  s.kw[1] = weight * k6.y;
  s.kw[2] = weight * k6.z;
  const double* r = e.r;
  const double Er[3][3] = {{0.0, -r[2], r[1]}, {r[2], 0.0, -r[0]}, {-r[1], r[0], 0.0}};  // e_j x r
  double Gr[3][3];                                                                    // w x (e_j x r)
  for (int j = 0; j < 3; ++j) cross3(c.f.w, Er[j], Gr[j]);
  for (int a = 0; a < 3; ++a) {
    s.kv[a] = s.kw[a].v;
    const double* Ku = s.kw[a].d.data() + 3;
    for (int j = 0; j < 3; ++j) {
      s.K[a][j] = s.kw[a].d[j] + Ku[0] * Gr[j][0] + Ku[1] * Gr[j][1] + Ku[2] * Gr[j][2];
      s.K[a][3 + j] = Ku[j];
      s.K[a][6 + j] = Ku[0] * Er[j][0] + Ku[1] * Er[j][1] + Ku[2] * Er[j][2];
    }
  }
}

// Adds the element's force w k and torque m x k and their pose and twist derivatives (each
// factor's derivative is zero in most slots: the load in p_z, theta_x, theta_y only, the stress
// not in p, the lever not in v and w). m: the lever R l_B (+ w (p - q) about a fixed point),
// world frame, turning with the body: m' = e_j x m0 + R l_B' (theta), R l_B' (p_z), and w e_j +
// w' (p - q) about a fixed point. Returns m for the vertex block.
GRFT_ALWAYS_INLINE void add_wrench(const Context& c, const Load& L, const Stress& s, double* m,
                                   detail::JacobianSums& out) {
  double(&y)[6][1 + kSlots] = out.y;
  for (int a = 0; a < 3; ++a) {
    double* Y = y[a];
    Y[0] += L.w * s.kv[a];
    Y[1 + kP + 2] += L.dw[0] * s.kv[a];
    for (int j = 0; j < 9; ++j) Y[1 + kTheta + j] += L.w * s.K[a][j];
    Y[1 + kTheta + 0] += L.dw[1] * s.kv[a];
    Y[1 + kTheta + 1] += L.dw[2] * s.kv[a];
  }
  double dm[6][3];  // p_x, p_y, p_z, theta_x, theta_y, theta_z
  rotate(c.f.R, L.l, m);
  double Rdl[3][3];  // R dl / d (p_z, theta_x, theta_y)
  for (int t = 0; t < 3; ++t) {
    const double dl[3] = {L.dl[0][t], L.dl[1][t], L.dl[2][t]};
    rotate(c.f.R, dl, Rdl[t]);
  }
  for (int j = 0; j < 3; ++j) {
    const double e[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
    cross3(e, m, dm[3 + j]);
  }
  for (int k = 0; k < 3; ++k) {
    dm[0][k] = dm[1][k] = 0.0;
    dm[2][k] = Rdl[0][k];
    dm[3][k] += Rdl[1][k];
    dm[4][k] += Rdl[2][k];
  }
  if (c.f.fixed_point) {
    for (int k = 0; k < 3; ++k) {
      m[k] += L.w * c.Pq[k];
      dm[k][k] += L.w;
      dm[2][k] += L.dw[0] * c.Pq[k];
      dm[3][k] += L.dw[1] * c.Pq[k];
      dm[4][k] += L.dw[2] * c.Pq[k];
    }
  }
  double t3[3];
  cross3(m, s.kv, t3);
  for (int a = 0; a < 3; ++a) y[3 + a][0] += t3[a];
  for (int q = 0; q < 6; ++q) {  // p and theta through m
    cross3(dm[q], s.kv, t3);
    for (int a = 0; a < 3; ++a) y[3 + a][1 + q] += t3[a];
  }
  for (int j = 0; j < 9; ++j) {  // theta, v, w through k
    const double kj[3] = {s.K[0][j], s.K[1][j], s.K[2][j]};
    cross3(m, kj, t3);
    for (int a = 0; a < 3; ++a) y[3 + a][1 + kTheta + j] += t3[a];
  }
}

// The shape derivatives per vertex coordinate (s9 = 3 k + a: vertex k, coordinate a) of the
// body-frame normal and centroid, the load and the lever. Moving P_k by e_a turns the cross
// product cr = (P_1 - P_0) x (P_2 - P_0) by e_a x g_k, g_k = P_{k+1} - P_{k+2}; the wet part of
// an element near the surface goes through the clip on dual vertices, a whole element in
// closed form (w = A sum d / 3, l = A/12 (sum P_j d_j + sum P_j sum d); both are linear in A).
struct Shape {
  double dn[9][3], dc[9][3], dw[9], dl[9][3];
};
GRFT_ALWAYS_INLINE void shape_tangents(const Context& c, const Element& e, Shape& T) {
  const Surface& S = c.S;
  const std::size_t i = e.i;
  double P[3][3];
  for (int k = 0; k < 3; ++k) P[k][0] = c.VA.x[k][i], P[k][1] = c.VA.y[k][i], P[k][2] = c.VA.z[k][i];
  const double A = S.area()[i], nb[3] = {S.nx()[i], S.ny()[i], S.nz()[i]};
  const double zb[3] = {c.zB[0].v, c.zB[1].v, c.zB[2].v}, zc = c.zc.v;
  const bool near = e.d < S.radius()[i];
  L12 w12, l12[3];
  if (near) {
    L12 Pd[3][3];
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) Pd[k][a] = L12::seed(P[k][a], 3 + 3 * k + a);
    const detail::ClipIntegralsT<L12> ci =
        detail::clip_integrals_at(Pd, L12(A), L12(zb[0]), L12(zb[1]), L12(zb[2]), L12(zc));
    w12 = ci.I;
    for (int a = 0; a < 3; ++a) l12[a] = ci.G[a];
  }
  const double cz = (zb[0] * (P[0][0] + P[1][0] + P[2][0]) + zb[1] * (P[0][1] + P[1][1] + P[2][1]) +
                     zb[2] * (P[0][2] + P[1][2] + P[2][2]));
  const double sd = 3.0 * zc - cz;  // sum d_k over the whole element
  double dv[3], G[3];
  for (int k = 0; k < 3; ++k) dv[k] = zc - (zb[0] * P[k][0] + zb[1] * P[k][1] + zb[2] * P[k][2]);
  for (int a = 0; a < 3; ++a)
    G[a] = A * detail::kTwelfth *
           (P[0][a] * dv[0] + P[1][a] * dv[1] + P[2][a] * dv[2] + (P[0][a] + P[1][a] + P[2][a]) * sd);
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const double g[3] = {P[k1][0] - P[k2][0], P[k1][1] - P[k2][1], P[k1][2] - P[k2][2]};
    for (int a = 0; a < 3; ++a) {
      const int s9 = 3 * k + a;
      const double ea[3] = {a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0};
      double dcr[3];
      cross3(ea, g, dcr);
      const double ndc = nb[0] * dcr[0] + nb[1] * dcr[1] + nb[2] * dcr[2], dA = 0.5 * ndc;
      for (int b = 0; b < 3; ++b) {
        T.dn[s9][b] = (dcr[b] - nb[b] * ndc) / (2.0 * A);
        T.dc[s9][b] = ea[b] * detail::kThird;
      }
      if (near) {
        T.dw[s9] = w12.d[3 + s9] + dA / A * w12.v;
        for (int b = 0; b < 3; ++b) T.dl[s9][b] = l12[b].d[3 + s9] + dA / A * l12[b].v;
      } else {
        T.dw[s9] = (dA * sd - A * zb[a]) * detail::kThird;
        for (int b = 0; b < 3; ++b)
          T.dl[s9][b] = dA / A * G[b] + A * detail::kTwelfth *
                                            (ea[b] * (dv[k] + sd) - (P[k][b] + P[0][b] + P[1][b] + P[2][b]) * zb[a]);
      }
    }
  }
}

// Adds the element's 6 x 9 vertex block into its vertices' columns: each coordinate moves the
// normal (the law sees n' = phi x n with phi = n x n', so k' = K_theta phi: its 6 tangents cover
// it), the centroid (u' = w x R c_B'), the load and the lever.
GRFT_ALWAYS_INLINE void add_vertex_block(const Context& c, const Element& e, const Load& L, const Shape& T,
                                         const Stress& s, const double* m, double* vcols) {
  for (int s9 = 0; s9 < 9; ++s9) {
    double dn[3], dr[3], phi[3], du[3], dk[3], dm[3], tA[3], tB[3];
    rotate(c.f.R, T.dn[s9], dn);
    rotate(c.f.R, T.dc[s9], dr);
    cross3(e.n, dn, phi);
    cross3(c.f.w, dr, du);
    for (int a = 0; a < 3; ++a) {
      const double* Kt = s.kw[a].d.data();
      dk[a] = Kt[0] * phi[0] + Kt[1] * phi[1] + Kt[2] * phi[2] + Kt[3] * du[0] + Kt[4] * du[1] + Kt[5] * du[2];
    }
    rotate(c.f.R, T.dl[s9], dm);
    if (c.f.fixed_point)
      for (int k = 0; k < 3; ++k) dm[k] += T.dw[s9] * c.Pq[k];
    cross3(dm, s.kv, tA);
    cross3(m, dk, tB);
    double* col = vcols + 6 * (3 * static_cast<std::size_t>(c.S.vertex_id(s9 / 3)[e.i]) + s9 % 3);
    for (int a = 0; a < 3; ++a) {
      col[a] += T.dw[s9] * s.kv[a] + L.w * dk[a];
      col[3 + a] += tA[a] + tB[a];
    }
  }
}

// Every element of the surface, one at a time: the double tests first (dry, at rest, not
// leading, not wet after the clip, outside a horizontal-only law), then the law on 6 tangents
// and the element's force and torque with their derivatives.
template <class Law, bool Vertices>
void jacobian_sweep(const Surface& S, const Law& law, const detail::JacobianFrame& f, detail::JacobianSums& out) {
  const Context c(S, f);
  const LeadWeight lw = lead_weight<Law>(f.ramp);
  for (std::size_t i = 0; i < S.size(); ++i) {
    Element e;
    if (!element_state<Law>(c, lw, i, e, out)) continue;
    Load L;
    if (!element_load(c, e, L)) continue;
    ++out.leading;
    if (L.cut > 0.0) ++out.clipped;
    if (Law::horizontal_only && std::abs(e.v[2]) > kHorizontalTolerance) {
      ++out.outside;  // counted, no force (as evaluate())
      continue;
    }
    Stress s;
    element_stress(law, c, e, lw, s);
    double m[3];
    add_wrench(c, L, s, m, out);
    if constexpr (Vertices) {
      Shape T;
      shape_tangents(c, e, T);
      add_vertex_block(c, e, L, T, s, m, out.vertices);
    }
  }
}

}  // namespace

void detail::pose_jacobian_sweep(const Surface& S, const Medium3D& medium, const JacobianFrame& f, JacobianSums& out) {
  std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        if (out.vertices) jacobian_sweep<L, true>(S, law, f, out);
        else jacobian_sweep<L, false>(S, law, f, out);
      },
      medium);
}

}  // namespace grft
