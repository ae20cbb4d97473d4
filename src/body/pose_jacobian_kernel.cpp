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
using D = detail::Dual<kSlots>;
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

struct V3D {
  D x, y, z;
};
GRFT_ALWAYS_INLINE V3D cross(const V3D& a, const V3D& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// A world vector a (value) turning with the body: its derivative along theta_j is e_j x a.
GRFT_ALWAYS_INLINE V3D turning(double ax, double ay, double az) {
  V3D r{D(ax), D(ay), D(az)};
  r.y.d[kTheta + 0] = -az, r.z.d[kTheta + 0] = ay;  // e_x x a = (0, -a_z, a_y)
  r.x.d[kTheta + 1] = az, r.z.d[kTheta + 1] = -ax;  // e_y x a = (a_z, 0, -a_x)
  r.x.d[kTheta + 2] = -ay, r.y.d[kTheta + 2] = ax;  // e_z x a = (-a_y, a_x, 0)
  return r;
}

struct Sums {
  D F[3], M[3];
};

// Every element of the surface, one at a time: the double tests first (dry, at rest, not
// leading, outside a horizontal-only law, not wet after the clip), then the dual arithmetic
// for the ones that carry force.
template <class Law>
void jacobian_sweep(const Surface& S, const Law& law, const detail::JacobianFrame& f, Sums& out,
                    detail::JacobianSums& counts) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double *A = S.area(), *rho = S.radius(), *slack = S.slack();
  const double *jxx = S.jxx(), *jyy = S.jyy(), *jzz = S.jzz(), *jxy = S.jxy(), *jyz = S.jyz(), *jzx = S.jzx();
  const detail::VertexArrays VA(S);
  const LeadWeight lwf = lead_weight<Law>(f.ramp);
  const double* R = f.R;
  // The body-frame up z_B = R^T z and zc = h - p_z as duals: z_B turns by -R^T (theta x z),
  // d z_B / d theta_j = R^T (z x e_j): (R_1., -R_0., 0).
  D zB[3], zc(f.h - f.p[2]);
  for (int k = 0; k < 3; ++k) {
    zB[k] = D(R[6 + k]);
    zB[k].d[kTheta + 0] = R[3 + k];
    zB[k].d[kTheta + 1] = -R[k];
  }
  zc.d[kP + 2] = -1.0;
  // The lever's offset P = p - q: zero about p_WB, else moving with p.
  V3D P{D(0.0), D(0.0), D(0.0)};
  if (f.fixed_point) {
    P = V3D{D(f.p[0] - f.q[0]), D(f.p[1] - f.q[1]), D(f.p[2] - f.q[2])};
    P.x.d[kP + 0] = P.y.d[kP + 1] = P.z.d[kP + 2] = 1.0;
  }
  const double w0 = f.w[0], w1 = f.w[1], w2 = f.w[2];
  const double R0 = R[0], R1 = R[1], R2 = R[2], R3 = R[3], R4 = R[4], R5 = R[5], R6 = R[6], R7 = R[7], R8 = R[8];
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
    // The load, exactly: the whole element below the band, else its wet part.
    D w, lB[3];
    double cut = 0.0;
    if (d < rho[i]) {
      const detail::ClipIntegralsT<D> c = detail::clip_integrals(VA, A[i], zB[0], zB[1], zB[2], zc, i);
      if (!(c.wet > 0.0)) continue;
      w = c.I;
      for (int k = 0; k < 3; ++k) lB[k] = c.G[k];
      cut = c.cut;
    } else {
      w = A[i] * (zc - (zB[0] * ax + zB[1] * ay + zB[2] * az));
      lB[0] = w * ax - (jxx[i] * zB[0] + jxy[i] * zB[1] + jzx[i] * zB[2]);
      lB[1] = w * ay - (jxy[i] * zB[0] + jyy[i] * zB[1] + jyz[i] * zB[2]);
      lB[2] = w * az - (jzx[i] * zB[0] + jyz[i] * zB[1] + jzz[i] * zB[2]);
    }
    ++counts.leading;
    if (cut > 0.0) ++counts.clipped;
    if (Law::horizontal_only && std::abs(vz) > kHorizontalTolerance) {
      ++counts.outside;  // counted, no force (as evaluate())
      continue;
    }
    // The law on the 6 tangents: n' = e_j x n (a vertical face keeps n_z = +0 with no
    // derivative, as evaluate()), v_hat' = (e_j - v_hat v_hat_j) / |u|.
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
    // The 12 tangents by the chain rule: u' = e_j (v), e_j x r (w), w x (e_j x r) (theta).
    const double Er[3][3] = {{0.0, -rz, ry}, {rz, 0.0, -rx}, {-ry, rx, 0.0}};  // e_j x r
    double Gr[3][3];                                                            // w x (e_j x r)
    for (int j = 0; j < 3; ++j) {
      Gr[j][0] = w1 * Er[j][2] - w2 * Er[j][1];
      Gr[j][1] = w2 * Er[j][0] - w0 * Er[j][2];
      Gr[j][2] = w0 * Er[j][1] - w1 * Er[j][0];
    }
    V3D ke;
    D* kc[3] = {&ke.x, &ke.y, &ke.z};
    for (int c = 0; c < 3; ++c) {
      D& y = *kc[c];
      y = D(kw[c].v);
      const double* Ku = kw[c].d.data() + 3;
      for (int j = 0; j < 3; ++j) {
        y.d[kV + j] = Ku[j];
        y.d[kW + j] = Ku[0] * Er[j][0] + Ku[1] * Er[j][1] + Ku[2] * Er[j][2];
        y.d[kTheta + j] = kw[c].d[j] + Ku[0] * Gr[j][0] + Ku[1] * Gr[j][1] + Ku[2] * Gr[j][2];
      }
    }
    const V3D fe{w * ke.x, w * ke.y, w * ke.z};
    // The lever m = R l_B + w P (world), turning with the body: m_j' = e_j x (R l_B) + R l_B'.
    V3D m = turning(R0 * lB[0].v + R1 * lB[1].v + R2 * lB[2].v, R3 * lB[0].v + R4 * lB[1].v + R5 * lB[2].v,
                    R6 * lB[0].v + R7 * lB[1].v + R8 * lB[2].v);
    for (int s = 0; s < kSlots; ++s) {
      m.x.d[s] += R0 * lB[0].d[s] + R1 * lB[1].d[s] + R2 * lB[2].d[s];
      m.y.d[s] += R3 * lB[0].d[s] + R4 * lB[1].d[s] + R5 * lB[2].d[s];
      m.z.d[s] += R6 * lB[0].d[s] + R7 * lB[1].d[s] + R8 * lB[2].d[s];
    }
    if (f.fixed_point) {
      m.x += w * P.x;
      m.y += w * P.y;
      m.z += w * P.z;
    }
    const V3D me = cross(m, ke);
    out.F[0] += fe.x;
    out.F[1] += fe.y;
    out.F[2] += fe.z;
    out.M[0] += me.x;
    out.M[1] += me.y;
    out.M[2] += me.z;
  }
}

}  // namespace

void detail::pose_jacobian_sweep(const Surface& S, const Medium3D& medium, const JacobianFrame& f, JacobianSums& out) {
  Sums s;
  std::visit([&](const auto& law) { jacobian_sweep(S, law, f, s, out); }, medium);
  for (int r = 0; r < 6; ++r) {
    const D& y = r < 3 ? s.F[r] : s.M[r - 3];
    out.y[r][0] = y.v;
    for (int k = 0; k < kSlots; ++k) out.y[r][1 + k] = y.d[k];
  }
}

}  // namespace grft
