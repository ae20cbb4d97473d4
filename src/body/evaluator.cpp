#include "grft/body/evaluator.hpp"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "grft/error.hpp"
#include "clip.hpp"
#include "kernel_state.hpp"

namespace grft {

using Eigen::Vector3d;

std::uint32_t state_flags(const Pose& X, const Twist& V, const EvalOptions& opt) {
  const bool finite = X.R_WB.allFinite() && X.p_WB.allFinite() && V.v_WB.allFinite() && V.w_WB.allFinite() &&
                      std::isfinite(opt.surface_z) && std::isfinite(opt.speed_floor) &&
                      (!opt.moment_point || opt.moment_point->allFinite());
  const double under = opt.underside_weight.value_or(1.0);  // unset: the law's, always in range
  if (!finite || !std::isfinite(opt.lead_ramp) || !std::isfinite(under)) return kNonFiniteInput;
  if (!(opt.speed_floor >= 0.0) || !valid_lead_ramp(opt.lead_ramp) || !valid_underside_weight(under))
    return kBadOption;
  const double orth = (X.R_WB.transpose() * X.R_WB - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth <= kRotationTolerance) || !(X.R_WB.determinant() > 0.0)) return kBadRotation;
  return kEvalOk;
}

Wrench3D Wrench3D::about(const Vector3d& q) const {
  Wrench3D w = *this;
  w.M = M + (point - q).cross(F);
  w.point = q;
  return w;
}

Evaluator::Evaluator(std::shared_ptr<const Surface> surface, Medium3D medium)
    : surface_(std::move(surface)), medium_(std::move(medium)) {
  require(surface_ != nullptr && surface_->size() > 0, "evaluator needs a non-empty surface");
}

Evaluator::Workspace Evaluator::make_workspace(bool store_elements) const {
  Workspace ws;
  const std::size_t n = surface_->size();
  ws.run_begin_.assign(surface_->clusters() + 1, 0);
  ws.run_end_.assign(surface_->clusters() + 1, 0);
  ws.band_begin_.assign(surface_->clusters() + 1, 0);
  ws.band_end_.assign(surface_->clusters() + 1, 0);
  ws.wet_cluster_.assign(surface_->clusters(), 0.0);
  ws.reach_.assign(surface_->radius(), surface_->radius() + n);
  ws.surface_ = surface_.get();
  ws.store_ = store_elements;
  if (store_elements) {
    ws.fx_.assign(n, 0.0);
    ws.fy_.assign(n, 0.0);
    ws.fz_.assign(n, 0.0);
    ws.scratch_.assign(n, 0.0);
  }
  return ws;
}

namespace {

// The state (R, p, v, w, q, h, floor2, and the underside weight of an element facing down)
// and what the kernels add to it.
struct Frame : detail::KernelState {
  LeadWeight lw;   // the leading weight (the law's rule, or its ramp)
  double lead_lo;  // the prefilter's threshold in n . v_hat: below it no element can lead
  // Per element, how near the surface its centroid may be and the element still be cut: its
  // radius, or 0 in a cluster classify proved wholly wet (the workspace's reach_).
  const double* reach = nullptr;
};

struct Sums {
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  int leading = 0, clipped = 0, outside = 0, slow = 0;
};

using detail::clip_integrals;
using detail::kThird;
using detail::kTwelfth;
using detail::VertexArrays;
using ClipIntegrals = detail::ClipIntegralsT<double>;

// The arrays an element's load reads, fetched before the simd loops (as VertexArrays).
struct LoadArrays {
  const double *A, *rho, *jxx, *jyy, *jzz, *jxy, *jyz, *jzx;
  VertexArrays V;
  // reach: the elements' radii as this evaluation takes them (Frame::reach).
  LoadArrays(const Surface& S, const double* reach)
      : A(S.area()), rho(reach), jxx(S.jxx()), jyy(S.jyy()), jzz(S.jzz()), jxy(S.jxy()), jyz(S.jyz()),
        jzx(S.jzx()), V(S) {}
};

// Element i's load w = int max(d, 0) dA and its body-frame first moment about the body origin,
// l = int y max(d, 0) dA, as both kernels take them. Main pass (Band = false): the elements
// wholly below the band (d >= rho, with rho = 0 in a cluster classify proved wholly wet:
// Frame::reach), w = A d, l = w c - J_B z_B (d linear over the element).
// Band pass: the elements near the surface (|d| < rho), exactly by clip_integrals. sel = 1
// when the element is submerged here, cut = 1 when the surface crosses it. (z0, z1, z2) = z in the body frame,
// zc = h - p_z, d and c the centroid's depth and body-frame position.
struct ElementLoad {
  double w, l[3], sel, cut;
};

template <bool Band>
GRFT_ALWAYS_INLINE ElementLoad element_load(const LoadArrays& L, double z0, double z1, double z2, double zc, double d,
                                            double cx, double cy, double cz, std::size_t i) {
  ElementLoad r;
  if (Band) {
    const ClipIntegrals c = clip_integrals(L.V, L.A[i], z0, z1, z2, zc, i);
    r.sel = (std::abs(d) < L.rho[i] ? 1.0 : 0.0) * c.wet;
    r.cut = c.cut;
    r.w = c.I;
    for (int k = 0; k < 3; ++k) r.l[k] = c.G[k];
  } else {
    r.sel = d >= L.rho[i] ? 1.0 : 0.0;
    r.cut = 0.0;
    r.w = L.A[i] * d;
    r.l[0] = r.w * cx - (L.jxx[i] * z0 + L.jxy[i] * z1 + L.jzx[i] * z2);
    r.l[1] = r.w * cy - (L.jxy[i] * z0 + L.jyy[i] * z1 + L.jyz[i] * z2);
    r.l[2] = r.w * cz - (L.jzx[i] * z0 + L.jyz[i] * z1 + L.jzz[i] * z2);
  }
  return r;
}

// Spans of a cluster's elements, [first, last) and [near.lo, near.hi): the candidates, d > -rho
// (if Depth) and leading in the prefilter's sense (if Lead), and among them those near the
// surface, d < rho (if Depth; without it the cluster is wholly submerged and has none). Min/max
// reductions, no per-element output.
struct Span {
  std::size_t lo, hi;
};
// Full: a whole cluster (e = b + kClusterSize), a compile-time trip count with no remainder.
// Spin: the body rotates, and u is the body-frame motion (spin->v, spin->w: the origin's
// velocity and the angular velocity); each element's velocity is v + w x c at its centroid c,
// not a unit vector: an element leads when n . u > lead_lo |u|, and one slower than twice the
// speed floor stays a candidate (the kernel decides which are at rest, and counts them).
struct SpinFrame {
  double v[3], w[3];
  double floor2;  ///< (2 speed_floor)^2: the two frames' speeds differ by rounding
};
template <bool Depth, bool Lead, bool Full, bool Spin>
GRFT_ALWAYS_INLINE void candidate_span(const Surface& S, double R6, double R7, double R8, double zc, const double* u,
                                       const SpinFrame* spin, double lead_lo, std::size_t b, std::size_t e,
                                       std::size_t& first, std::size_t& last, Span& near) {
  const double *cxa = S.cx() + b, *cya = S.cy() + b, *cza = S.cz() + b, *nxa = S.nx() + b, *nya = S.ny() + b,
               *nza = S.nz() + b;
  const double* rho = S.radius() + b;
  const double u0 = Spin ? spin->v[0] : u[0], u1 = Spin ? spin->v[1] : u[1], u2 = Spin ? spin->v[2] : u[2];
  const double w0 = Spin ? spin->w[0] : 0.0, w1 = Spin ? spin->w[1] : 0.0, w2 = Spin ? spin->w[2] : 0.0;
  const double floor2 = Spin ? spin->floor2 : 0.0;
  const std::size_t len = Full ? Surface::kClusterSize : e - b;
  std::size_t lo_i = len, hi_i = 0, nlo = len, nhi = 0;
#pragma omp simd reduction(min : lo_i, nlo) reduction(max : hi_i, nhi)
  for (std::size_t i = 0; i < len; ++i) {
    bool cand = true, close = false;
    const double d = Depth ? zc - (R6 * cxa[i] + R7 * cya[i] + R8 * cza[i]) : 0.0;
    if (Depth) cand = d > -rho[i];
    if (Lead) {
      bool lead;
      if (Spin) {
        const double cx = cxa[i], cy = cya[i], cz = cza[i];
        const double ux = u0 + (w1 * cz - w2 * cy), uy = u1 + (w2 * cx - w0 * cz), uz = u2 + (w0 * cy - w1 * cx);
        const double ndu = nxa[i] * ux + nya[i] * uy + nza[i] * uz, uu = ux * ux + uy * uy + uz * uz;
        lead = ndu > lead_lo * std::sqrt(uu) || uu <= floor2;
      } else {
        lead = nxa[i] * u0 + nya[i] * u1 + nza[i] * u2 > lead_lo;
      }
      cand = Depth ? cand && lead : lead;
    }
    if (Depth) close = cand && d < rho[i];
    lo_i = std::min(lo_i, cand ? i : len);
    hi_i = std::max(hi_i, cand ? i + 1 : 0);
    nlo = std::min(nlo, close ? i : len);
    nhi = std::max(nhi, close ? i + 1 : 0);
  }
  first = b + lo_i;
  last = b + hi_i;
  near = {b + nlo, b + nhi};
}
template <bool Depth, bool Lead, bool Spin>
GRFT_ALWAYS_INLINE void candidate_span(const Surface& S, double R6, double R7, double R8, double zc, const double* u,
                                       const SpinFrame* spin, double lead_lo, std::size_t b, std::size_t e,
                                       std::size_t& first, std::size_t& last, Span& near) {
  if (e - b == Surface::kClusterSize)
    candidate_span<Depth, Lead, true, Spin>(S, R6, R7, R8, zc, u, spin, lead_lo, b, e, first, last, near);
  else
    candidate_span<Depth, Lead, false, Spin>(S, R6, R7, R8, zc, u, spin, lead_lo, b, e, first, last, near);
}

// Pass 1's output: spans of candidates, and spans of the candidates near the surface (the
// workspace's arrays, room for one span per cluster each), and how many of each; and which
// clusters are proven wholly wet.
struct SpanLists {
  std::size_t *main_begin, *main_end, *band_begin, *band_end;
  // 1 if proven wholly wet, else 0, per cluster; and each element's reach (Frame::reach),
  // rewritten only where a cluster's flag changes, so a stable pose costs no stores.
  double *wet_cluster, *reach;
};
struct Runs {
  std::size_t main = 0, band = 0;
};
// Appends [lo, hi) to a list of spans, merged with the last one when they meet or overlap.
// Each span is lengthened to a multiple of `quantum` elements, the kernel's vector length (not
// past the surface's size): GCC finishes a vector loop with a scalar remainder loop, which cost
// 11% of Li's kernel time when the spans ended anywhere. The kernels test every element
// themselves (depth, leading, band), so the elements added carry exactly their own force, zero
// or not, and merging keeps the spans disjoint, so none is taken twice.
GRFT_ALWAYS_INLINE void append_span(std::size_t* begin, std::size_t* end, std::size_t& n, std::size_t lo,
                                    std::size_t hi, std::size_t size, std::size_t quantum) {
  auto padded = [size, quantum](std::size_t b, std::size_t e) {
    return std::min(size, b + (e - b + quantum - 1) / quantum * quantum);
  };
  if (n > 0 && lo <= end[n - 1]) {
    end[n - 1] = padded(begin[n - 1], std::max(end[n - 1], hi));
  } else {
    begin[n] = lo;
    end[n] = padded(lo, hi);
    ++n;
  }
}

// Pass 1: which elements can carry force. Cheap and vectorised: the centroid's depth, and the
// leading test in the body frame (translating: n_B . R^T v_hat, the same number as n_W . v_hat;
// rotating: n_B . u_B against |u_B| at each centroid, SpinFrame). A candidate is (partly)
// submerged and leading (or, rotating, nearly at rest). Whole
// clusters are decided first when they can be: skipped if dry (centre depth + radius <= 0, so
// every member has d <= -rho) or, translating, facing away (the largest n . u over the normal
// cone below the prefilter's threshold with a 1e-9 margin); taken whole if wholly submerged
// (centre depth - radius > 0, so every member has d > rho: none is near the surface) and
// wholly leading. The candidates near the surface (|d| < rho, so in clusters that are not
// wholly submerged) go to the band pass as well, whose spans are the second list.
template <bool Rotating>
Runs classify(const Surface& S, const Frame& f, const double* u_B, const SpinFrame* spin, const SpanLists& sp,
              std::size_t quantum) {
  const std::size_t n = S.size();
  const double R6 = f.R[6], R7 = f.R[7], R8 = f.R[8], zc = f.h - f.p[2];
  const double u0 = u_B[0], u1 = u_B[1], u2 = u_B[2];
  const double lo = f.lead_lo;
  const double *kx = S.cluster_cx(), *ky = S.cluster_cy(), *kz = S.cluster_cz(), *kr = S.cluster_radius();
  const double *ax = S.cluster_ax(), *ay = S.cluster_ay(), *az = S.cluster_az();
  const double *kc = S.cluster_cos(), *ks = S.cluster_sin();
  const double* box[9];
  for (int j = 0; j < 9; ++j) box[j] = S.cluster_box(j);
  Runs runs;
  for (std::size_t k = 0; k < S.clusters(); ++k) {
    const std::size_t b = k * Surface::kClusterSize, e = std::min(n, b + Surface::kClusterSize);
    const double cd = zc - (R6 * kx[k] + R7 * ky[k] + R8 * kz[k]);  // the centre's depth
    // The flag, before any cluster is skipped: a skipped cluster's elements may lie in padding.
    auto flag = [&](bool wet) {
      const double v = wet ? 1.0 : 0.0;
      if (sp.wet_cluster[k] == v) return;
      sp.wet_cluster[k] = v;
      if (wet) std::fill(sp.reach + b, sp.reach + e, 0.0);
      else std::copy(S.radius() + b, S.radius() + e, sp.reach + b);
    };
    if (cd + kr[k] <= 0.0) {  // dry
      flag(false);
      continue;
    }
    // Wholly submerged: centre depth - radius > 0, so each member has d > 0 > -rho.
    const bool sub_all = cd - kr[k] > 0.0;
    // Else proven wholly wet by the cluster's box (Surface::cluster_box): every vertex is at
    // least cd - sum_j |z . a_j| deep. A long face lying deep (a rod's side, a box foot's
    // sole: rho larger than the depth) then takes the main pass, not the band's clipping: its
    // elements' reach is 0 (sp.reach), so an element is taken as wet in whichever span it
    // lies (the spans are padded across clusters).
    bool wet_all = false;
    if (!sub_all && cd > 0.0) {
      double ext = 0.0;
      for (int j = 0; j < 3; ++j) ext += std::abs(R6 * box[3 * j][k] + R7 * box[3 * j + 1][k] + R8 * box[3 * j + 2][k]);
      wet_all = cd - ext > 0.0;
    }
    flag(wet_all);
    // Translating, over the normal cone (axis at phi from the motion, half-angle theta): the
    // largest n . u is cos(phi - theta) (the cluster faces away if it is below the
    // prefilter's threshold, with a 1e-9 margin), the smallest cos(phi + theta) when phi,
    // theta < 90 deg (wholly leading if it is above it). Rotating, the velocity differs across
    // the cluster, and each element is tested (candidate_span's Spin).
    bool lead_all = false;
    if (!Rotating && kc[k] > 0.0) {
      const double cphi = ax[k] * u0 + ay[k] * u1 + az[k] * u2;
      const double sphi = std::sqrt(std::max(0.0, 1.0 - cphi * cphi));
      if (cphi < kc[k] && cphi * kc[k] + sphi * ks[k] + 1e-9 < lo) continue;  // faces away
      lead_all = cphi > 0.0 && cphi * kc[k] - sphi * ks[k] - 1e-9 > lo;
    }
    // The span of candidates, testing per element only what the cluster did not decide (the
    // kernel masks the non-candidates inside the span).
    std::size_t first = b, last = e;
    Span near{e, b};
    if (!(sub_all || wet_all) || !lead_all) {
      if (sub_all || wet_all)
        candidate_span<false, true, Rotating>(S, R6, R7, R8, zc, u_B, spin, lo, b, e, first, last, near);
      else if (lead_all) candidate_span<true, false, false>(S, R6, R7, R8, zc, u_B, spin, lo, b, e, first, last, near);
      else candidate_span<true, true, Rotating>(S, R6, R7, R8, zc, u_B, spin, lo, b, e, first, last, near);
      if (first >= last) continue;
    }
    append_span(sp.main_begin, sp.main_end, runs.main, first, last, n, quantum);
    if (near.lo < near.hi) append_span(sp.band_begin, sp.band_end, runs.band, near.lo, near.hi, n, quantum);
  }
  return runs;
}

// Band = false: the main pass over a candidate span. It integrates the leading elements wholly
// below the surface band (centroid depth d >= rho, so every vertex is submerged). Band = true:
// the pass over a span of candidates near the surface (classify's second list), which
// integrates the elements within rho of it exactly: each one's wet part by clip_integrals, cut
// or not, in the same simd loop. The sums are taken in the body frame, F_B = sum w_i k_B,i and
// M_B = sum l_i x k_B,i (k_B = R^T k, w_i and l_i the element's load and body-frame first
// moment), then F = R F_B and M = R M_B + (p - q) x F: no centroid or second moment is rotated
// per element.
template <class Law, bool Rotating, bool Store, bool Band>
void sweep(const Surface& S, const Law& law, const Frame& f, std::size_t begin, std::size_t end, double* fxo,
           double* fyo, double* fzo, Sums& out) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double* rho = f.reach;  // the radius, or 0 in a cluster proven wholly wet (Frame::reach)
  const LoadArrays LA(S, rho);
  const double* slack = S.slack();
  const double R0 = f.R[0], R1 = f.R[1], R2 = f.R[2], R3 = f.R[3], R4 = f.R[4], R5 = f.R[5], R6 = f.R[6],
               R7 = f.R[7], R8 = f.R[8];
  const double px = f.p[0], py = f.p[1], pz = f.p[2], h = f.h, floor2 = f.floor2;
  const double qx = f.q[0], qy = f.q[1], qz = f.q[2];
  const double v0 = f.v[0], v1 = f.v[1], v2 = f.v[2], w0 = f.w[0], w1 = f.w[1], w2 = f.w[2];
  // Read here, not through f in the loop: a member read under a mask there (moving ? f.lw(...)
  // : 0) is a masked load GCC cannot vectorise, and the whole loop ran scalar (issue 36).
  const LeadWeight lw = f.lw;
  const double under = f.under;
  double Fx = 0, Fy = 0, Fz = 0, Mx = 0, My = 0, Mz = 0;
  std::int64_t lead_n = 0, outside_n = 0, slow_n = 0, clip_n = 0;  // 64-bit: see PlateTable3D::at_diamond
#pragma omp simd reduction(+ : Fx, Fy, Fz, Mx, My, Mz, lead_n, outside_n, slow_n, clip_n)
  for (std::size_t i = begin; i < end; ++i) {
    const double bx = nxa[i], by = nya[i], bz = nza[i];
    const double nx = R0 * bx + R1 * by + R2 * bz, ny = R3 * bx + R4 * by + R5 * bz, nz0 = R6 * bx + R7 * by + R8 * bz;
    const double ax = cxa[i], ay = cya[i], az = cza[i];
    const double rz = R6 * ax + R7 * ay + R8 * az;
    const double d = h - (rz + pz);
    double ux = v0, uy = v1, uz = v2;
    if (Rotating) {  // the centroid's velocity
      const double rx = R0 * ax + R1 * ay + R2 * az, ry = R3 * ax + R4 * ay + R5 * az;
      ux += w1 * rz - w2 * ry;
      uy += w2 * rx - w0 * rz;
      uz += w0 * ry - w1 * rx;
    }
    const double sp2 = ux * ux + uy * uy + uz * uz;
    const bool moving = sp2 > floor2;
    const double is = moving ? 1.0 / std::sqrt(moving ? sp2 : 1.0) : 0.0;
    const double vx = ux * is, vy = uy * is, vz = uz * is;
    // Within the normal's slack of a tie, at the tie (Surface::slack): a vertical face's n_z is
    // 0 (at least within kVerticalTolerance, for any mesh), and the leading test is shifted by
    // the slack, so float32 rounding cannot flip the element's force.
    const double tau = slack[i];
    const double nz = std::abs(nz0) <= std::max(tau, kVerticalTolerance) ? 0.0 : nz0;
    const double ndv = nx * vx + ny * vy + nz * vz;
    const double lead = moving ? lw(Law::inclusive ? ndv + tau : ndv - tau) : 0.0;
    const Stress3 k = law.stress(nx, ny, nz, vx, vy, vz);
    // The element's load and body-frame moment; the sums run in the body frame (k_B = R^T k).
    const ElementLoad E = element_load<Band>(LA, R6, R7, R8, h - pz, d, ax, ay, az, i);
    const double wgt = E.w, lx = E.l[0], ly = E.l[1], lz = E.l[2], sel = E.sel, cutf = E.cut;
    const double onw = lead * sel;  // the leading weight of a submerged element; doubles: no bool && bool
    const bool on = onw > 0.0;
    // A horizontal-only law gives an element moving out of the horizontal no force (counted).
    const double outside = Law::horizontal_only && std::abs(vz) > kHorizontalTolerance ? 1.0 : 0.0;
    const double force = onw * (1.0 - outside) * (nz < 0.0 ? under : 1.0);
    const double kx = force > 0.0 ? force * k.x : 0.0, ky = force > 0.0 ? force * k.y : 0.0,
                 kz = force > 0.0 ? force * k.z : 0.0;
    const double bkx = R0 * kx + R3 * ky + R6 * kz, bky = R1 * kx + R4 * ky + R7 * kz,
                 bkz = R2 * kx + R5 * ky + R8 * kz;
    Fx += wgt * bkx;
    Fy += wgt * bky;
    Fz += wgt * bkz;
    Mx += ly * bkz - lz * bky;
    My += lz * bkx - lx * bkz;
    Mz += lx * bky - ly * bkx;
    const double fx = wgt * kx, fy = wgt * ky, fz = wgt * kz;
    const std::int64_t on_n = on ? 1 : 0;
    lead_n += on_n;
    if (Band) clip_n += cutf > 0.0 ? on_n : 0;
    if (!Band) slow_n += moving ? 0 : (d > -rho[i] ? 1 : 0);
    if (Law::horizontal_only) outside_n += outside > 0.0 ? on_n : 0;  // no bool && bool: see below
    // The band pass's span also holds elements the main pass stored: only its own.
    if (Store && (!Band || std::abs(d) < rho[i])) {
      fxo[i] = fx;
      fyo[i] = fy;
      fzo[i] = fz;
    }
  }
  // World frame: F = R F_B, M = R M_B + (p - q) x F.
  const double FW[3] = {R0 * Fx + R1 * Fy + R2 * Fz, R3 * Fx + R4 * Fy + R5 * Fz, R6 * Fx + R7 * Fy + R8 * Fz};
  const double pq[3] = {px - qx, py - qy, pz - qz};
  for (int c = 0; c < 3; ++c) out.F[c] += FW[c];
  out.M[0] += R0 * Mx + R1 * My + R2 * Mz + pq[1] * FW[2] - pq[2] * FW[1];
  out.M[1] += R3 * Mx + R4 * My + R5 * Mz + pq[2] * FW[0] - pq[0] * FW[2];
  out.M[2] += R6 * Mx + R7 * My + R8 * Mz + pq[0] * FW[1] - pq[1] * FW[0];
  out.leading += static_cast<int>(lead_n);
  out.outside += static_cast<int>(outside_n);
  out.slow += static_cast<int>(slow_n);
  out.clipped += static_cast<int>(clip_n);
}

// A horizontally translating body (and the plate table translating in any direction, since it
// reads the horizontal velocity only): every element moves with the same unit velocity u, so
// each law is evaluated in the motion frame (u, w = z x u, z), where the velocity is x and the
// normal is (a, b, n_z) = (n_B . u_B, n_B . w_B, n_B . z_B) (each law is invariant under
// rotations about z; Law::along_x), and no normal is rotated per element. The stress is
// k_i = a_i u + c_i w + b_i z. The plate table has no lateral part (c_i = 0, Law::lateral), and
// its sums take scalar weights:
//   F = u sum w_i a_i + z sum w_i b_i,                       w_i = A_i d_i,
//   M = R [S_a x u_B + S_b x z_B] + (p - q) x F,  S_a = sum a_i l_i,  l_i as in sweep();
// Li and the 3D-RFT sum k_B = a_i u_B + c_i w_B + b_i z_B in the body frame, as sweep() does
// (six sums take fewer registers than the twelve scalar-weight ones would).
struct MotionSums {
  double Wa = 0, Wb = 0, Sa[3] = {0, 0, 0}, Sb[3] = {0, 0, 0};  // the table
  double FB[3] = {0, 0, 0}, MB[3] = {0, 0, 0};                  // Li and the 3D-RFT
};

// The motion frame in world (W) and body (B) components; v = the unit velocity in the body
// frame (the table's leading test takes its vertical part too).
struct MotionFrame {
  double uW[3], wW[3], uB[3], wB[3], vB[3];
};

// 256-bit vectors for this kernel (when the build enables AVX-512): it is bound by its table
// gathers per element, and on the AMD Zen 4 of the benchmark machine 4-wide gathers are
// cheaper per element than 8-wide ones (about 10% on the table's whole call; the general
// kernel, bound by arithmetic, is faster 8 wide). docs/performance.md has the measurement.
#if defined(__GNUC__) && !defined(__clang__)
#define GRFT_GATHER_BOUND __attribute__((target("prefer-vector-width=256")))
#else
#define GRFT_GATHER_BOUND
#endif
// The kernels' vector lengths in doubles with AVX-512 (classify pads spans to them; narrower
// builds take padded spans too, a multiple of their own length): the table's motion-frame
// kernel under GRFT_GATHER_BOUND, and every other kernel.
constexpr std::size_t kGatherBoundLanes = 4, kLanes = 8;

// One pass over [begin, end) (Band: as in sweep()), inlined into the two entry points below,
// which differ in vector width.
template <class Law, bool Store, bool Band>
GRFT_ALWAYS_INLINE void translating_pass(const Surface& S, const Law& law, const Frame& f, const MotionFrame& m,
                                         std::size_t begin, std::size_t end, double* fxo, double* fyo, double* fzo,
                                         Sums& out, MotionSums& ms) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double* rho = f.reach;  // the radius, or 0 in a cluster proven wholly wet (Frame::reach)
  const LoadArrays LA(S, rho);
  const double* slack = S.slack();
  const double z0 = f.R[6], z1 = f.R[7], z2 = f.R[8];  // z in the body frame
  const double u0 = m.uB[0], u1 = m.uB[1], u2 = m.uB[2], c0 = m.wB[0], c1 = m.wB[1], c2 = m.wB[2];
  const double v0 = m.vB[0], v1 = m.vB[1], v2 = m.vB[2];
  const double zc = f.h - f.p[2], vz = f.v[2];  // moving: evaluate() returned earlier at rest
  const double vzh = vz / std::sqrt(f.v[0] * f.v[0] + f.v[1] * f.v[1] + f.v[2] * f.v[2]);
  // read here: a masked load of them in the loop fails
  const double uW0 = m.uW[0], uW1 = m.uW[1], wW0 = m.wW[0], wW1 = m.wW[1];
  const LeadWeight lw = f.lw;
  const double under = f.under;
  // Out of the horizontal (kHorizontalTolerance): a horizontal-only law gives no force (counted).
  const bool vertical =
      std::abs(vz) > kHorizontalTolerance * std::sqrt(f.v[0] * f.v[0] + f.v[1] * f.v[1] + f.v[2] * f.v[2]);
  const double in_model = Law::horizontal_only && vertical ? 0.0 : 1.0;
  double Wa = 0, Wb = 0, Sa0 = 0, Sa1 = 0, Sa2 = 0, Sb0 = 0, Sb1 = 0, Sb2 = 0;  // the table
  double Fx = 0, Fy = 0, Fz = 0, Mx = 0, My = 0, Mz = 0;                          // lateral laws
  std::int64_t lead_n = 0, clip_n = 0;  // 64-bit: see PlateTable3D::at_diamond
#pragma omp simd reduction(+ : Wa, Wb, Sa0, Sa1, Sa2, Sb0, Sb1, Sb2, Fx, Fy, Fz, Mx, My, Mz, lead_n, clip_n)
  for (std::size_t i = begin; i < end; ++i) {
    const double bx = nxa[i], by = nya[i], bz = nza[i], cx = cxa[i], cy = cya[i], cz = cza[i];
    const double d = zc - (z0 * cx + z1 * cy + z2 * cz);
    // The load and its body-frame moment (element_load: as in sweep()).
    const ElementLoad E = element_load<Band>(LA, z0, z1, z2, zc, d, cx, cy, cz, i);
    const double wgt = E.w, lx = E.l[0], ly = E.l[1], lz = E.l[2], sel = E.sel, cutf = E.cut;
    const double a = bx * u0 + by * u1 + bz * u2, nz0 = bx * z0 + by * z1 + bz * z2;
    const double b = Law::lateral ? bx * c0 + by * c1 + bz * c2 : 0.0;
    // The slack, as in sweep().
    const double tau = slack[i];
    const double nz = std::abs(nz0) <= std::max(tau, kVerticalTolerance) ? 0.0 : nz0;
    // n . v: the table's velocity may have a vertical part (vzh, of the unit velocity); the
    // other laws come here only when it has none, and then n . v = a.
    const double ndv = Law::horizontal_only ? bx * v0 + by * v1 + bz * v2 + (nz - nz0) * vzh : a;
    // Leading and submerged, as a 0/1 double: "bool && bool" here makes GCC choose byte-wide
    // vectors (factor 64) and give the loop up.
    const double on = lw(Law::inclusive ? ndv + tau : ndv - tau) * sel;
    // The mask folded into the law's last product (its outputs are finite for any unit normal).
    const Stress3 k = law.along_x(a, b, nz, on * in_model * (nz < 0.0 ? under : 1.0));
    const double ka = k.x, kb = k.z, kc = Law::lateral ? k.y : 0.0;
    if constexpr (Law::lateral) {
      const double bkx = ka * u0 + kc * c0 + kb * z0, bky = ka * u1 + kc * c1 + kb * z1,
                   bkz = ka * u2 + kc * c2 + kb * z2;
      Fx += wgt * bkx;
      Fy += wgt * bky;
      Fz += wgt * bkz;
      Mx += ly * bkz - lz * bky;
      My += lz * bkx - lx * bkz;
      Mz += lx * bky - ly * bkx;
    } else {
      Wa += wgt * ka;
      Wb += wgt * kb;
      Sa0 += ka * lx;
      Sa1 += ka * ly;
      Sa2 += ka * lz;
      Sb0 += kb * lx;
      Sb1 += kb * ly;
      Sb2 += kb * lz;
    }
    const std::int64_t on_n = on > 0.0 ? 1 : 0;
    lead_n += on_n;
    if (Band) clip_n += cutf > 0.0 ? on_n : 0;
    if (Store && (!Band || std::abs(d) < rho[i])) {  // as in sweep()
      fxo[i] = wgt * (ka * uW0 + kc * wW0);
      fyo[i] = wgt * (ka * uW1 + kc * wW1);
      fzo[i] = wgt * kb;
    }
  }
  ms.Wa += Wa;
  ms.Wb += Wb;
  const double Sa[3] = {Sa0, Sa1, Sa2}, Sb[3] = {Sb0, Sb1, Sb2}, FB[3] = {Fx, Fy, Fz}, MB[3] = {Mx, My, Mz};
  for (int r = 0; r < 3; ++r) ms.Sa[r] += Sa[r], ms.Sb[r] += Sb[r], ms.FB[r] += FB[r], ms.MB[r] += MB[r];
  out.leading += static_cast<int>(lead_n);
  out.clipped += static_cast<int>(clip_n);
  if (Law::horizontal_only && vertical) out.outside += static_cast<int>(lead_n);
}

// The entry points: Li and the 3D-RFT are bound by arithmetic and run 8 wide; the table, bound
// by its gathers, 4 wide (GRFT_GATHER_BOUND).
template <class Law, bool Store, bool Band>
void sweep_translating(const Surface& S, const Law& law, const Frame& f, const MotionFrame& m, std::size_t begin,
                       std::size_t end, double* fxo, double* fyo, double* fzo, Sums& out, MotionSums& ms) {
  translating_pass<Law, Store, Band>(S, law, f, m, begin, end, fxo, fyo, fzo, out, ms);
}
template <bool Store, bool Band>
GRFT_GATHER_BOUND void sweep_translating_table(const Surface& S, const PlateTable3D& law, const Frame& f,
                                               const MotionFrame& m, std::size_t begin, std::size_t end, double* fxo,
                                               double* fyo, double* fzo, Sums& out, MotionSums& ms) {
  translating_pass<PlateTable3D, Store, Band>(S, law, f, m, begin, end, fxo, fyo, fzo, out, ms);
}

// Adds the motion-frame sums to the world wrench.
void add_motion(const Frame& f, const MotionFrame& mf, const MotionSums& ms, bool lateral, Sums& s) {
  const double* R = f.R;
  auto cross = [](const double* x, const double* y, int r) {
    return x[(r + 1) % 3] * y[(r + 2) % 3] - x[(r + 2) % 3] * y[(r + 1) % 3];
  };
  double F[3], m[3];
  if (lateral) {  // F = R F_B, m_B = M_B
    for (int r = 0; r < 3; ++r) F[r] = R[3 * r] * ms.FB[0] + R[3 * r + 1] * ms.FB[1] + R[3 * r + 2] * ms.FB[2];
    for (int r = 0; r < 3; ++r) m[r] = ms.MB[r];
  } else {  // F = Wa u + Wb z, m_B = S_a x u_B + S_b x z_B
    const double* z = f.R + 6;
    F[0] = ms.Wa * mf.uW[0];
    F[1] = ms.Wa * mf.uW[1];
    F[2] = ms.Wb;
    for (int r = 0; r < 3; ++r) m[r] = cross(ms.Sa, mf.uB, r) + cross(ms.Sb, z, r);
  }
  const double pq[3] = {f.p[0] - f.q[0], f.p[1] - f.q[1], f.p[2] - f.q[2]};
  for (int r = 0; r < 3; ++r) {
    s.F[r] += F[r];
    s.M[r] += R[3 * r] * m[0] + R[3 * r + 1] * m[1] + R[3 * r + 2] * m[2] + cross(pq, F, r);
  }
}

bool finite3(const Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Wrench3D Evaluator::evaluate(const Pose& X, const Twist& V, const EvalOptions& opt, Workspace& ws) const noexcept {
  Wrench3D w;
  const Vector3d q = opt.moment_point.value_or(X.p_WB);
  w.point = q;
  // A workspace made for an evaluator of another surface is a non-finite input too (its spans
  // do not fit, and its copy of the radii is another surface's, even where the sizes agree).
  if (ws.surface_ != surface_.get() || ws.run_begin_.size() != surface_->clusters() + 1 ||
      ws.band_begin_.size() != surface_->clusters() + 1 || ws.wet_cluster_.size() != surface_->clusters() ||
      ws.reach_.size() != surface_->size()) {
    w.flags |= kNonFiniteInput;
    return w;
  }
  // The one rule for bad states, shared with wrench_jacobian (a controller may pass a drifted
  // or garbage matrix: the laws assume unit normals).
  if (const std::uint32_t bad = state_flags(X, V, opt)) {
    w.flags |= bad;
    return w;
  }
  Frame f;
  detail::fill_kernel_state(f, X, V, opt, q, opt.underside_weight.value_or(default_underside_weight(medium_)));
  // The prefilter's threshold (with margins for the body-frame rounding of n . v): the rule's,
  // or the ramp's lower end.
  std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        f.lw = lead_weight<L>(opt.lead_ramp);
        f.lead_lo = L::inclusive ? -2 * kLeadTolerance - opt.lead_ramp - surface_->max_slack() : 0.5 * kLeadTolerance;
      },
      medium_);
  const bool rotating = V.w_WB.squaredNorm() > 0.0;
  const bool store = ws.store_;
  double* fx = store ? ws.fx_.data() : nullptr;
  double* fy = store ? ws.fy_.data() : nullptr;
  double* fz = store ? ws.fz_.data() : nullptr;
  if (store) {
    std::fill(ws.fx_.begin(), ws.fx_.end(), 0.0);
    std::fill(ws.fy_.begin(), ws.fy_.end(), 0.0);
    std::fill(ws.fz_.begin(), ws.fz_.end(), 0.0);
  }
  // Body-frame direction of motion for the translation-only leading test.
  // The body-frame motion (R^T v, R^T w): for the prefilter's leading test at each centroid
  // when rotating, and, normalised (u_B), for the translation-only leading test.
  SpinFrame spin;
  for (int k = 0; k < 3; ++k) {
    spin.v[k] = X.R_WB(0, k) * V.v_WB[0] + X.R_WB(1, k) * V.v_WB[1] + X.R_WB(2, k) * V.v_WB[2];
    spin.w[k] = X.R_WB(0, k) * V.w_WB[0] + X.R_WB(1, k) * V.w_WB[1] + X.R_WB(2, k) * V.w_WB[2];
  }
  spin.floor2 = 4.0 * f.floor2;
  double u_B[3] = {0, 0, 0};
  const double vv = V.v_WB.norm();
  if (vv > 0.0)
    for (int k = 0; k < 3; ++k) u_B[k] = spin.v[k] / vv;
  // Translating at (or below) the speed floor: no element moves, nothing carries force. Said
  // here once, so the translating kernels need no at-rest case.
  if (!rotating && !(vv > opt.speed_floor)) {
    w.flags |= kSpeedBelowFloor;
    return w;
  }
  Sums s;
  std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        // Spans of candidates; the full kernel runs on those only (about a quarter of a
        // half-submerged body moving horizontally).
        const SpanLists sp{ws.run_begin_.data(), ws.run_end_.data(), ws.band_begin_.data(), ws.band_end_.data(),
                           ws.wet_cluster_.data(), ws.reach_.data()};
        // Translating horizontally (the table: in any direction), in the motion frame.
        const bool motion_frame = !rotating && (L::horizontal_only || f.v[2] == 0.0);
        // Spans in multiples of the kernel's vector length (docs/performance.md).
        const std::size_t quantum = std::is_same_v<L, PlateTable3D> && motion_frame ? kGatherBoundLanes : kLanes;
        const Runs runs = rotating ? classify<true>(*surface_, f, u_B, &spin, sp, quantum)
                                   : classify<false>(*surface_, f, u_B, nullptr, sp, quantum);
        // Every main pass, then every band pass (which stores only its own elements' forces
        // over those the main passes stored).
        f.reach = ws.reach_.data();
        auto passes = [&](auto&& pass) {
          for (std::size_t r = 0; r < runs.main; ++r) pass(sp.main_begin[r], sp.main_end[r], std::false_type{}, f);
          for (std::size_t r = 0; r < runs.band; ++r) pass(sp.band_begin[r], sp.band_end[r], std::true_type{}, f);
        };
        if (motion_frame) {
          // u: the unit horizontal velocity (zero for the table's vertical motion, as in the law).
          const double vh = std::hypot(f.v[0], f.v[1]);
          MotionFrame mf;
          mf.uW[0] = vh > 0 ? f.v[0] / vh : 0.0;
          mf.uW[1] = vh > 0 ? f.v[1] / vh : 0.0;
          mf.uW[2] = 0.0;
          mf.wW[0] = -mf.uW[1];  // z x u
          mf.wW[1] = mf.uW[0];
          mf.wW[2] = 0.0;
          for (int k = 0; k < 3; ++k) {
            mf.uB[k] = X.R_WB(0, k) * mf.uW[0] + X.R_WB(1, k) * mf.uW[1];
            mf.wB[k] = X.R_WB(0, k) * mf.wW[0] + X.R_WB(1, k) * mf.wW[1];
            mf.vB[k] = u_B[k];
          }
          MotionSums ms;
          passes([&](std::size_t b, std::size_t e, auto band, const Frame& fr) {
            constexpr bool B = decltype(band)::value;
            if constexpr (std::is_same_v<L, PlateTable3D>) {
              if (store) sweep_translating_table<true, B>(*surface_, law, fr, mf, b, e, fx, fy, fz, s, ms);
              else sweep_translating_table<false, B>(*surface_, law, fr, mf, b, e, nullptr, nullptr, nullptr, s, ms);
            } else {
              if (store) sweep_translating<L, true, B>(*surface_, law, fr, mf, b, e, fx, fy, fz, s, ms);
              else sweep_translating<L, false, B>(*surface_, law, fr, mf, b, e, nullptr, nullptr, nullptr, s, ms);
            }
          });
          add_motion(f, mf, ms, L::lateral, s);
          return;
        }
        passes([&](std::size_t b, std::size_t e, auto band, const Frame& fr) {
          constexpr bool B = decltype(band)::value;
          if (rotating) {
            if (store) sweep<L, true, true, B>(*surface_, law, fr, b, e, fx, fy, fz, s);
            else sweep<L, true, false, B>(*surface_, law, fr, b, e, nullptr, nullptr, nullptr, s);
          } else {
            if (store) sweep<L, false, true, B>(*surface_, law, fr, b, e, fx, fy, fz, s);
            else sweep<L, false, false, B>(*surface_, law, fr, b, e, nullptr, nullptr, nullptr, s);
          }
        });
      },
      medium_);
  if (store) {
    // The kernels stored at array positions; the workspace's arrays are by input index.
    const Surface& S = *surface_;
    for (auto* v : {&ws.fx_, &ws.fy_, &ws.fz_}) {
      for (std::size_t i = 0; i < v->size(); ++i) ws.scratch_[S.input_index(i)] = (*v)[i];
      v->swap(ws.scratch_);
    }
  }
  w.F = Vector3d(s.F[0], s.F[1], s.F[2]);
  w.M = Vector3d(s.M[0], s.M[1], s.M[2]);
  if (!finite3(w.F) || !finite3(w.M)) {
    w.F.setZero();
    w.M.setZero();
    w.flags |= kOverflow;
    return w;
  }
  w.leading = s.leading;
  w.clipped = s.clipped;
  w.outside_model = s.outside;
  if (s.outside) w.flags |= kOutsideModel;
  // Elements of a spinning body at (nearly) rest: its axis passes through them.
  if (s.slow) w.flags |= kSpeedBelowFloor;
  if (surface_->open()) w.flags |= kOpenSurface;
  return w;
}

void Evaluator::evaluate_batch(const Pose* X, const Twist* V, std::size_t n, const EvalOptions& opt,
                               Wrench3D* out, const double* surface_z) const {
  tbb::enumerable_thread_specific<Workspace> scratch([this] { return make_workspace(false); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
    Workspace& ws = scratch.local();
    EvalOptions o = opt;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (surface_z) o.surface_z = surface_z[i];
      out[i] = evaluate(X[i], V[i], o, ws);
    }
  });
}

}  // namespace grft
