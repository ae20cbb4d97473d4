// Evaluator::jacobian: the wrench and its derivatives with respect to the pose and the twist,
// by forward-mode dual numbers (dual.hpp) through the evaluator's own per-element arithmetic:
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
// The sums' tangents (pose_jacobian.hpp): 0-2 p_WB, 3-5 theta, 6-8 v_WB, 9-11 w_WB.
constexpr int kSlots = detail::kJacobianSlots, kP = 0, kTheta = 3, kV = 6, kW = 9;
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
// A float-pair table read as TreersFractions::lookup does, with its interval's slope per unit t.
struct Lookup {
  double value, slope;
};
GRFT_ALWAYS_INLINE Lookup pair_lookup(const std::uint64_t* w, double t, std::int64_t last) {
  using I = detail::LookupIndex;
  const I t0 = static_cast<I>(t), l = static_cast<I>(last), i = t0 < l ? t0 : l;
  const double f = t - static_cast<double>(i);
  const TreersFractions::Ends e = TreersFractions::ends(w[i]);
  return {e.lo + f * (e.hi - e.lo), e.hi - e.lo};
}
}  // namespace

template <>
GRFT_ALWAYS_INLINE PlateTable3D::Pair<L6> PlateTable3D::at_diamond<L6>(const L6& p) const {
  const double t = p.v * scale_;
  using I = detail::LookupIndex;
  const I t0 = static_cast<I>(t), last = static_cast<I>(last_), i = t0 < last ? t0 : last;
  const double f = t - static_cast<double>(i);
  return {with_slope(kf_[i] + f * dkf_[i], dkf_[i] * scale_, p), with_slope(kz_[i] + f * dkz_[i], dkz_[i] * scale_, p)};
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
  const double tb = (pb.v + 1.0) * half_, tg = (pg.v + 1.0) * half_;
  using I = detail::LookupIndex;
  const I last = static_cast<I>(last_);
  const I b0 = static_cast<I>(tb), ib = b0 < last ? b0 : last;
  const I g0 = static_cast<I>(tg), ig = g0 < last ? g0 : last;
  const double fb = tb - static_cast<double>(ib), fg = tg - static_cast<double>(ig);
  const I c = 4 * (ig * static_cast<I>(cells_) + ib);
  const std::uint64_t* q = cell_.data();
  // The twist term as in the double form, and its slopes in (fb, fg).
  const bool tri = ib + ig == static_cast<I>(crease_diagonal_);
  const double w = tri ? std::max(0.0, fb + fg - 1.0) : fb * fg;
  const double wb = tri ? (fb + fg - 1.0 > 0.0 ? 1.0 : 0.0) : fg, wg = tri ? wb : fb;
  using E = TreersFractions::Ends;
  const E x0 = TreersFractions::ends(q[c]), x1 = TreersFractions::ends(q[c + 1]);
  const E z0 = TreersFractions::ends(q[c + 2]), z1 = TreersFractions::ends(q[c + 3]);
  Pair<L6> r{L6(x0.lo + fb * x0.hi + fg * x1.lo + w * x1.hi), L6(z0.lo + fb * z0.hi + fg * z1.lo + w * z1.hi)};
  const double xb = half_ * (x0.hi + wb * x1.hi), xg = half_ * (x1.lo + wg * x1.hi);
  const double zb = half_ * (z0.hi + wb * z1.hi), zg = half_ * (z1.lo + wg * z1.hi);
  for (int k = 0; k < kLawSlots; ++k) {
    r.x.d[k] = xb * pb.d[k] + xg * pg.d[k];
    r.z.d[k] = zb * pb.d[k] + zg * pg.d[k];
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
  const double g1 = k[1] + 2 * k[4] * x1 + k[7] * x2 + k[9] * x3 + 3 * k[10] * x11 + k[13] * x22 + 2 * k[14] * (x1 * x2) +
                    2 * k[17] * (x1 * x3) + k[18] * x33 + k[19] * (x2 * x3);
  const double g2 = k[2] + 2 * k[5] * x2 + k[7] * x1 + k[8] * x3 + 3 * k[11] * x22 + 2 * k[13] * (x1 * x2) + k[14] * x11 +
                    k[15] * x33 + 2 * k[16] * (x2 * x3) + k[19] * (x1 * x3);
  const double g3 = k[3] + 2 * k[6] * x3 + k[8] * x2 + k[9] * x1 + 3 * k[12] * x33 + 2 * k[15] * (x2 * x3) + k[16] * x22 +
                    k[17] * x11 + 2 * k[18] * (x1 * x3) + k[19] * (x1 * x2);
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
// With shape derivatives: the same 3 and the element's 9 vertex coordinates (3 + 3 k + a:
// vertex k, coordinate a).
using L12 = detail::Dual<12>;

struct Sums {
  // Per row (F_x, F_y, F_z, M_x, M_y, M_z): the value and its 12 derivatives.
  double y[6][1 + kSlots] = {};
};

GRFT_ALWAYS_INLINE void cross3(const double* a, const double* b, double* r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

// Every element of the surface, one at a time: the double tests first (dry, at rest, not
// leading, outside a horizontal-only law, not wet after the clip), then the law on 6 tangents
// and the element's force and torque with their 12 derivatives, written out by block (each
// factor's derivative is zero in most slots: the load in p_z, theta_x, theta_y only, the
// stress not in p, the lever not in v and w).
template <class Law, bool Vertices>
void jacobian_sweep(const Surface& S, const Law& law, const detail::JacobianFrame& f, Sums& out,
                    detail::JacobianSums& counts) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double *A = S.area(), *rho = S.radius(), *slack = S.slack();
  const double *jxx = S.jxx(), *jyy = S.jyy(), *jzz = S.jzz(), *jxy = S.jxy(), *jyz = S.jyz(), *jzx = S.jzx();
  const detail::VertexArrays VA(S);
  const std::uint32_t* vid[3] = {S.vertex_id(0), S.vertex_id(1), S.vertex_id(2)};
  double* vcols = counts.vertices;  // 6 x 3 n_vertices, column-major (Vertices only)
  const LeadWeight lwf = lead_weight<Law>(f.ramp);
  const double* R = f.R;
  const double R0 = R[0], R1 = R[1], R2 = R[2], R3 = R[3], R4 = R[4], R5 = R[5], R6 = R[6], R7 = R[7], R8 = R[8];
  L3 zB[3], zc(f.h - f.p[2]);
  double dzB[2][3];  // d z_B / d theta_x, d theta_y
  for (int k = 0; k < 3; ++k) {
    zB[k] = L3(R[6 + k]);
    zB[k].d[1] = dzB[0][k] = R[3 + k];
    zB[k].d[2] = dzB[1][k] = -R[k];
  }
  zc.d[0] = -1.0;
  const double Pq[3] = {f.p[0] - f.q[0], f.p[1] - f.q[1], f.p[2] - f.q[2]};  // p - q (fixed point)
  const double w0 = f.w[0], w1 = f.w[1], w2 = f.w[2];
  double(&y)[6][1 + kSlots] = out.y;
  for (std::size_t i = 0; i < S.size(); ++i) {
    const double ax = cxa[i], ay = cya[i], az = cza[i];
    const double rx = R0 * ax + R1 * ay + R2 * az, ry = R3 * ax + R4 * ay + R5 * az, rz = R6 * ax + R7 * ay + R8 * az;
    const double d = f.h - (rz + f.p[2]);
    if (!(d > -rho[i])) continue;  // dry
    // The centroid's velocity u = v + w x r (as sweep()).
    const double ux = f.v[0] + (w1 * rz - w2 * ry), uy = f.v[1] + (w2 * rx - w0 * rz), uz = f.v[2] + (w0 * ry - w1 * rx);
    const double sp2 = ux * ux + uy * uy + uz * uz;
    if (!(sp2 > f.floor2)) {
      ++counts.slow;
      continue;
    }
    const double is = 1.0 / std::sqrt(sp2);
    const double vx = ux * is, vy = uy * is, vz = uz * is;
    const double bx = nxa[i], by = nya[i], bz = nza[i];
    const double nx = R0 * bx + R1 * by + R2 * bz, ny = R3 * bx + R4 * by + R5 * bz, nz0 = R6 * bx + R7 * by + R8 * bz;
    const double tau = slack[i];
    const bool vertical = std::abs(nz0) <= std::max(tau, kVerticalTolerance);
    const double nz = vertical ? 0.0 : nz0;
    const double shift = Law::inclusive ? tau : -tau;
    const double lead = lwf(nx * vx + ny * vy + nz * vz + shift);
    if (!(lead > 0.0)) continue;
    // The load w = int max(d, 0) dA and the body-frame lever l_B = int y max(d, 0) dA, exactly
    // (the whole element below the band, else its wet part), with their derivatives in
    // (p_z, theta_x, theta_y).
    double w, dw[3], l[3], dl[3][3];
    double cut = 0.0;
    // With shape derivatives, per vertex coordinate (s9 = 3 k + a: vertex k, coordinate a): the
    // body-frame normal and centroid, the load and the lever. Moving P_k by e_a turns the
    // cross product cr = (P_1 - P_0) x (P_2 - P_0) by e_a x g_k, g_k = P_{k+1} - P_{k+2}; the
    // wet part of an element near the surface through the clip on dual vertices, the rest in
    // closed form (the whole triangle: w = A sum d / 3, l = A/12 (sum P_j d_j + sum P_j sum d)).
    double vdn[9][3], vdc[9][3], vdw[9], vdl[9][3];
    if constexpr (Vertices) {
      double P[3][3];
      for (int k = 0; k < 3; ++k) P[k][0] = VA.x[k][i], P[k][1] = VA.y[k][i], P[k][2] = VA.z[k][i];
      const double nb[3] = {bx, by, bz}, len = 2.0 * A[i];
      const bool near = d < rho[i];
      L12 lv12[3], w12;
      if (near) {
        L12 Pd[3][3], zB12[3], zc12(zc.v);
        for (int k = 0; k < 3; ++k) {
          for (int c = 0; c < 3; ++c) Pd[k][c] = L12::seed(P[k][c], 3 + 3 * k + c);
          zB12[k] = L12(zB[k].v);
        }
        L12 A12(A[i]);
        const detail::ClipIntegralsT<L12> ci = detail::clip_integrals_at(Pd, A12, zB12[0], zB12[1], zB12[2], zc12);
        if (!(ci.wet > 0.0)) continue;
        w12 = ci.I;
        for (int c = 0; c < 3; ++c) lv12[c] = ci.G[c];
      }
      // The whole element (the clip's I and G are linear in A: their A-derivative is (I, G) / A).
      const double sdv = 3.0 * (zc.v - (R6 * ax + R7 * ay + R8 * az));  // sum d_k (whole element)
      const double zb[3] = {R6, R7, R8};
      double Gw[3];
      for (int c = 0; c < 3; ++c) {
        double t = 0.0;
        for (int j = 0; j < 3; ++j) t += P[j][c] * (zc.v - (zb[0] * P[j][0] + zb[1] * P[j][1] + zb[2] * P[j][2]));
        Gw[c] = A[i] * detail::kTwelfth * (t + (P[0][c] + P[1][c] + P[2][c]) * sdv);
      }
      for (int k = 0; k < 3; ++k) {
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double g[3] = {P[k1][0] - P[k2][0], P[k1][1] - P[k2][1], P[k1][2] - P[k2][2]};
        const double dk_ = zc.v - (zb[0] * P[k][0] + zb[1] * P[k][1] + zb[2] * P[k][2]);
        for (int a2 = 0; a2 < 3; ++a2) {
          const int s9 = 3 * k + a2;
          const double e[3] = {a2 == 0 ? 1.0 : 0.0, a2 == 1 ? 1.0 : 0.0, a2 == 2 ? 1.0 : 0.0};
          double dcr[3];
          cross3(e, g, dcr);
          const double ndc = nb[0] * dcr[0] + nb[1] * dcr[1] + nb[2] * dcr[2];
          for (int c = 0; c < 3; ++c) {
            vdn[s9][c] = (dcr[c] - nb[c] * ndc) / len;
            vdc[s9][c] = e[c] * detail::kThird;
          }
          const double dA = 0.5 * ndc;
          if (near) {
            vdw[s9] = w12.d[3 + s9] + dA / A[i] * w12.v;
            for (int c = 0; c < 3; ++c) vdl[s9][c] = lv12[c].d[3 + s9] + dA / A[i] * lv12[c].v;
          } else {
            vdw[s9] = dA * sdv * detail::kThird - A[i] * zb[a2] * detail::kThird;
            for (int c = 0; c < 3; ++c)
              vdl[s9][c] = dA / A[i] * Gw[c] +
                           A[i] * detail::kTwelfth *
                               (e[c] * (dk_ + sdv) - (P[k][c] + P[0][c] + P[1][c] + P[2][c]) * zb[a2]);
          }
        }
      }
    }
    if (d < rho[i]) {
      const detail::ClipIntegralsT<L3> c = detail::clip_integrals(VA, A[i], zB[0], zB[1], zB[2], zc, i);
      if (!(c.wet > 0.0)) continue;
      w = c.I.v;
      for (int t = 0; t < 3; ++t) dw[t] = c.I.d[t];
      for (int k = 0; k < 3; ++k) {
        l[k] = c.G[k].v;
        for (int t = 0; t < 3; ++t) dl[k][t] = c.G[k].d[t];
      }
      cut = c.cut;
    } else {
      const double Ai = A[i], a[3] = {ax, ay, az};
      const double zb[3] = {R6, R7, R8};
      const double J[3][3] = {{jxx[i], jxy[i], jzx[i]}, {jxy[i], jyy[i], jyz[i]}, {jzx[i], jyz[i], jzz[i]}};
      w = Ai * (zc.v - (zb[0] * ax + zb[1] * ay + zb[2] * az));
      dw[0] = -Ai;
      for (int t = 0; t < 2; ++t) dw[1 + t] = -Ai * (dzB[t][0] * ax + dzB[t][1] * ay + dzB[t][2] * az);
      for (int k = 0; k < 3; ++k) {
        l[k] = w * a[k] - (J[k][0] * zb[0] + J[k][1] * zb[1] + J[k][2] * zb[2]);
        dl[k][0] = dw[0] * a[k];
        for (int t = 0; t < 2; ++t)
          dl[k][1 + t] = dw[1 + t] * a[k] - (J[k][0] * dzB[t][0] + J[k][1] * dzB[t][1] + J[k][2] * dzB[t][2]);
      }
    }
    ++counts.leading;
    if (cut > 0.0) ++counts.clipped;
    if (Law::horizontal_only && std::abs(vz) > kHorizontalTolerance) {
      ++counts.outside;  // counted, no force (as evaluate())
      continue;
    }
    // The law on 6 tangents: n' = e_j x n (a vertical face keeps n_z = +0 with no derivative,
    // as evaluate()), v_hat' = (e_j - v_hat v_hat_j) / |u|.
    L6 n6[3] = {L6(nx), L6(ny), L6(nz)}, v6[3] = {L6(vx), L6(vy), L6(vz)};
    n6[1].d[0] = -nz0, n6[2].d[0] = ny;
    n6[0].d[1] = nz0, n6[2].d[1] = -nx;
    n6[0].d[2] = -ny, n6[1].d[2] = nx;
    if (vertical) n6[2] = L6(0.0);
    const double vv[3] = {vx, vy, vz};
    for (int c = 0; c < 3; ++c)
      for (int j = 0; j < 3; ++j) v6[c].d[3 + j] = ((c == j ? 1.0 : 0.0) - vv[c] * vv[j]) * is;
    const Stress3T<L6> k6 = law.stress(n6[0], n6[1], n6[2], v6[0], v6[1], v6[2]);
    // The leading weight: on the ramp c + s (n . v_hat + shift), else the rule's constant; and
    // the underside weight.
    L6 weight(lead);
    if (f.ramp > 0.0 && lead < 1.0)
      weight = lwf.c + lwf.s * (n6[0] * v6[0] + n6[1] * v6[1] + n6[2] * v6[2] + shift);
    if (nz < 0.0) weight *= f.under;
    const L6 kw[3] = {weight * k6.x, weight * k6.y, weight * k6.z};
    // The stress's derivatives in theta, v, w by the chain rule: u' = w x (e_j x r) (theta),
    // e_j (v), e_j x r (w). K[c][slot - 3].
    const double Er[3][3] = {{0.0, -rz, ry}, {rz, 0.0, -rx}, {-ry, rx, 0.0}};  // e_j x r
    double Gr[3][3];                                                            // w x (e_j x r)
    for (int j = 0; j < 3; ++j) cross3(f.w, Er[j], Gr[j]);
    double kv[3], K[3][9];
    for (int c = 0; c < 3; ++c) {
      kv[c] = kw[c].v;
      const double* Ku = kw[c].d.data() + 3;
      for (int j = 0; j < 3; ++j) {
        K[c][j] = kw[c].d[j] + Ku[0] * Gr[j][0] + Ku[1] * Gr[j][1] + Ku[2] * Gr[j][2];
        K[c][3 + j] = Ku[j];
        K[c][6 + j] = Ku[0] * Er[j][0] + Ku[1] * Er[j][1] + Ku[2] * Er[j][2];
      }
    }
    // The force w k: p_z and theta through w, theta, v, w through k.
    for (int c = 0; c < 3; ++c) {
      double* Y = y[c];
      Y[0] += w * kv[c];
      Y[1 + kP + 2] += dw[0] * kv[c];
      for (int j = 0; j < 9; ++j) Y[1 + kTheta + j] += w * K[c][j];
      Y[1 + kTheta + 0] += dw[1] * kv[c];
      Y[1 + kTheta + 1] += dw[2] * kv[c];
    }
    // The lever m = R l_B (+ w (p - q) about a fixed point), world frame, turning with the body:
    // m' = e_j x m0 + R l_B' (theta), R l_B' (p_z), and w e_j + w' (p - q) about a fixed point.
    double m[3], dm[6][3];  // dm: p_x, p_y, p_z, theta_x, theta_y, theta_z
    const double Rl[3] = {R0 * l[0] + R1 * l[1] + R2 * l[2], R3 * l[0] + R4 * l[1] + R5 * l[2],
                          R6 * l[0] + R7 * l[1] + R8 * l[2]};
    double Rdl[3][3];  // R dl / d (p_z, theta_x, theta_y)
    for (int t = 0; t < 3; ++t) {
      Rdl[t][0] = R0 * dl[0][t] + R1 * dl[1][t] + R2 * dl[2][t];
      Rdl[t][1] = R3 * dl[0][t] + R4 * dl[1][t] + R5 * dl[2][t];
      Rdl[t][2] = R6 * dl[0][t] + R7 * dl[1][t] + R8 * dl[2][t];
    }
    for (int k = 0; k < 3; ++k) {
      m[k] = Rl[k];
      dm[0][k] = dm[1][k] = 0.0;
      dm[2][k] = Rdl[0][k];
    }
    for (int j = 0; j < 3; ++j) {
      const double e[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
      cross3(e, Rl, dm[3 + j]);
    }
    for (int k = 0; k < 3; ++k) {
      dm[3][k] += Rdl[1][k];
      dm[4][k] += Rdl[2][k];
    }
    if (f.fixed_point) {
      for (int k = 0; k < 3; ++k) {
        m[k] += w * Pq[k];
        dm[k][k] += w;
        dm[2][k] += dw[0] * Pq[k];
        dm[3][k] += dw[1] * Pq[k];
        dm[4][k] += dw[2] * Pq[k];
      }
    }
    // The torque m x k.
    double t3[3];
    cross3(m, kv, t3);
    for (int c = 0; c < 3; ++c) y[3 + c][0] += t3[c];
    for (int s = 0; s < 6; ++s) {  // p and theta through m
      cross3(dm[s], kv, t3);
      for (int c = 0; c < 3; ++c) y[3 + c][1 + s] += t3[c];
    }
    for (int j = 0; j < 9; ++j) {  // theta, v, w through k
      const double kj[3] = {K[0][j], K[1][j], K[2][j]};
      cross3(m, kj, t3);
      for (int c = 0; c < 3; ++c) y[3 + c][1 + kTheta + j] += t3[c];
    }
    if constexpr (Vertices) {
      // Each vertex coordinate moves the normal (the law sees n' = phi x n with phi = n x n',
      // so k' = K_theta phi: the 6 law tangents cover it), the centroid (u' = w x R c_B'), the
      // load and the lever. The element's 6 x 9 block lands on its vertices' columns.
      for (int s9 = 0; s9 < 9; ++s9) {
        const double* dnB = vdn[s9];
        const double* dcB = vdc[s9];
        const double dn[3] = {R0 * dnB[0] + R1 * dnB[1] + R2 * dnB[2], R3 * dnB[0] + R4 * dnB[1] + R5 * dnB[2],
                              R6 * dnB[0] + R7 * dnB[1] + R8 * dnB[2]};
        const double dr[3] = {R0 * dcB[0] + R1 * dcB[1] + R2 * dcB[2], R3 * dcB[0] + R4 * dcB[1] + R5 * dcB[2],
                              R6 * dcB[0] + R7 * dcB[1] + R8 * dcB[2]};
        const double nw[3] = {nx, ny, nz0};
        double phi[3], du[3];
        cross3(nw, dn, phi);
        cross3(f.w, dr, du);
        double dk[3];
        for (int c = 0; c < 3; ++c) {
          const double* Kt = kw[c].d.data();
          dk[c] = Kt[0] * phi[0] + Kt[1] * phi[1] + Kt[2] * phi[2] + Kt[3] * du[0] + Kt[4] * du[1] + Kt[5] * du[2];
        }
        const double dwv = vdw[s9];
        const double* dlB = vdl[s9];
        double dmv[3] = {R0 * dlB[0] + R1 * dlB[1] + R2 * dlB[2], R3 * dlB[0] + R4 * dlB[1] + R5 * dlB[2],
                         R6 * dlB[0] + R7 * dlB[1] + R8 * dlB[2]};
        if (f.fixed_point)
          for (int k = 0; k < 3; ++k) dmv[k] += dwv * Pq[k];
        double tA[3], tB[3];
        cross3(dmv, kv, tA);
        cross3(m, dk, tB);
        double* col = vcols + 6 * (3 * static_cast<std::size_t>(vid[s9 / 3][i]) + s9 % 3);
        for (int c = 0; c < 3; ++c) {
          col[c] += dwv * kv[c] + w * dk[c];
          col[3 + c] += tA[c] + tB[c];
        }
      }
    }
  }
}

}  // namespace

void detail::pose_jacobian_sweep(const Surface& S, const Medium3D& medium, const JacobianFrame& f, JacobianSums& out) {
  Sums s;
  std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        if (out.vertices) jacobian_sweep<L, true>(S, law, f, s, out);
        else jacobian_sweep<L, false>(S, law, f, s, out);
      },
      medium);
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k <= kSlots; ++k) out.y[r][k] = s.y[r][k];
}

}  // namespace grft
