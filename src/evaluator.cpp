#include "grft/evaluator.hpp"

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

namespace grft {

using Eigen::Vector3d;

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
  ws.depth_.assign(n, 0.0);
  ws.run_begin_.assign(surface_->clusters() + 1, 0);
  ws.run_end_.assign(surface_->clusters() + 1, 0);
  ws.store_ = store_elements;
  if (store_elements) {
    ws.fx_.assign(n, 0.0);
    ws.fy_.assign(n, 0.0);
    ws.fz_.assign(n, 0.0);
  }
  return ws;
}

namespace {

struct Frame {
  double R[9];  // row-major R_WB
  double p[3], v[3], w[3], q[3];
  double h, floor2;
  bool rotating;
  double vhat[3];  // v / |v| when translating above the speed floor (every element's direction)
};

struct Sums {
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  int leading = 0, clipped = 0, outside = 0, slow = 0;
};

// One element near the free surface, exactly: with depth linear over the triangle, the wet
// part's integrals of depth I = int max(d, 0) dA and first moment G = int (r - q) max(d, 0) dA
// in closed form. A triangle with vertex depths d_i and area A has I = A sum d_i / 3 and
// G = A/12 (sum r_i d_i + sum r_i sum d_i). One wet vertex a: the wet part is the corner
// triangle (a, a + t_b (b - a), a + t_c (c - a)), t = d_a / (d_a - d), area A t_b t_c, depths
// (d_a, 0, 0). One dry vertex c: the whole triangle minus the dry corner at c, likewise. Areas
// are ratios of the element's own, so no square root and no polygon is needed.
// Multiplications, not divisions by constants (GCC keeps a division without -ffast-math).
constexpr double kThird = 1.0 / 3.0, kTwelfth = 1.0 / 12.0;

template <class Law>
void clip_element(const Surface& S, const Law& law, const Frame& f, std::size_t i, Sums& s, double* fx, double* fy,
                  double* fz) {
  const double* R = f.R;
  double B[3][3], P[3][3], d[3];
  int wet = 0;
  for (int k = 0; k < 3; ++k) {  // the vertex depths first: half the band is dry
    S.vertex(i, k, B[k][0], B[k][1], B[k][2]);
    d[k] = f.h - (R[6] * B[k][0] + R[7] * B[k][1] + R[8] * B[k][2] + f.p[2]);
    wet += d[k] >= 0 ? 1 : 0;
  }
  if (wet == 0) return;
  for (int k = 0; k < 3; ++k) {  // relative to the moment point
    const double x = B[k][0], y = B[k][1], z = B[k][2];
    P[k][0] = R[0] * x + R[1] * y + R[2] * z + f.p[0] - f.q[0];
    P[k][1] = R[3] * x + R[4] * y + R[5] * z + f.p[1] - f.q[1];
    P[k][2] = R[6] * x + R[7] * y + R[8] * z + f.p[2] - f.q[2];
  }
  const double nx = R[0] * S.nx()[i] + R[1] * S.ny()[i] + R[2] * S.nz()[i];
  const double ny = R[3] * S.nx()[i] + R[4] * S.ny()[i] + R[5] * S.nz()[i];
  const double nz = R[6] * S.nx()[i] + R[7] * S.ny()[i] + R[8] * S.nz()[i];
  // centroid relative to the body origin
  const double rx = (P[0][0] + P[1][0] + P[2][0]) * kThird + f.q[0] - f.p[0];
  const double ry = (P[0][1] + P[1][1] + P[2][1]) * kThird + f.q[1] - f.p[1];
  const double rz = (P[0][2] + P[1][2] + P[2][2]) * kThird + f.q[2] - f.p[2];
  double vx = f.vhat[0], vy = f.vhat[1], vz = f.vhat[2];  // translating: the same for all
  if (f.rotating) {
    const double ux = f.v[0] + f.w[1] * rz - f.w[2] * ry;
    const double uy = f.v[1] + f.w[2] * rx - f.w[0] * rz;
    const double uz = f.v[2] + f.w[0] * ry - f.w[1] * rx;
    const double sp2 = ux * ux + uy * uy + uz * uz;
    if (!(sp2 > f.floor2)) {
      ++s.slow;
      return;
    }
    const double is = 1.0 / std::sqrt(sp2);
    vx = ux * is, vy = uy * is, vz = uz * is;
  }
  if (!leads<Law>(nx * vx + ny * vy + nz * vz)) return;
  const Stress3 k = law.stress(nx, ny, nz, vx, vy, vz);
  const double A = S.area()[i];
  // The full triangle's integrals.
  const double sd = d[0] + d[1] + d[2];
  double I = A * sd * kThird, G[3];
  for (int c = 0; c < 3; ++c)
    G[c] = A * kTwelfth * (P[0][c] * d[0] + P[1][c] * d[1] + P[2][c] * d[2] + (P[0][c] + P[1][c] + P[2][c]) * sd);
  if (wet != 3) {
    // The corner vertex: the wet one (wet == 1) or the dry one (wet == 2).
    const bool want = wet == 1;
    const int a = (d[0] >= 0) == want ? 0 : ((d[1] >= 0) == want ? 1 : 2), b = (a + 1) % 3, c2 = (a + 2) % 3;
    const double tb = d[a] / (d[a] - d[b]), tc = d[a] / (d[a] - d[c2]);
    const double Ac = A * tb * tc, Ic = Ac * d[a] * kThird;
    double Gc[3];
    for (int c = 0; c < 3; ++c) {
      const double pb = P[a][c] + tb * (P[b][c] - P[a][c]), pc = P[a][c] + tc * (P[c2][c] - P[a][c]);
      Gc[c] = Ac * d[a] * kTwelfth * (2.0 * P[a][c] + pb + pc);
    }
    if (want) {
      I = Ic;
      for (int c = 0; c < 3; ++c) G[c] = Gc[c];
    } else {
      I -= Ic;
      for (int c = 0; c < 3; ++c) G[c] -= Gc[c];
    }
  }
  const double Fx = I * k.x, Fy = I * k.y, Fz = I * k.z;
  s.F[0] += Fx;
  s.F[1] += Fy;
  s.F[2] += Fz;
  s.M[0] += G[1] * k.z - G[2] * k.y;
  s.M[1] += G[2] * k.x - G[0] * k.z;
  s.M[2] += G[0] * k.y - G[1] * k.x;
  ++s.leading;
  if (wet != 3) ++s.clipped;  // near the surface but wholly below is not cut
  if (Law::horizontal_only && std::abs(vz) > 1e-9) ++s.outside;
  if (fx) fx[i] = Fx, fy[i] = Fy, fz[i] = Fz;
}

// Pass 1: which elements can carry force. Cheap and vectorised: the centroid's depth, and for a
// pure translation the leading test in the body frame (n_B . R^T v_hat, the same number as
// n_W . v_hat). A candidate is (partly) submerged and, when translating, leading. Whole
// clusters are decided first when they can be: dry (centre depth + radius <= 0, so every
// member has d <= -rho), or, translating, facing away (the largest n . u over the normal cone,
// cos(phi - theta), below the prefilter's threshold with a 1e-9 margin).
template <bool Inclusive, bool Rotating>
std::size_t classify(const Surface& S, const Frame& f, const double* u_B, std::size_t* run_begin,
                     std::size_t* run_end) {
  const std::size_t n = S.size();
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double* rho = S.radius();
  const double R6 = f.R[6], R7 = f.R[7], R8 = f.R[8], zc = f.h - f.p[2];
  const double u0 = u_B[0], u1 = u_B[1], u2 = u_B[2];
  const double lo = Inclusive ? -2 * kLeadTolerance : 0.5 * kLeadTolerance;
  const double *kx = S.cluster_cx(), *ky = S.cluster_cy(), *kz = S.cluster_cz(), *kr = S.cluster_radius();
  const double *ax = S.cluster_ax(), *ay = S.cluster_ay(), *az = S.cluster_az();
  const double *kc = S.cluster_cos(), *ks = S.cluster_sin();
  std::size_t runs = 0;
  for (std::size_t k = 0; k < S.clusters(); ++k) {
    const std::size_t b = k * Surface::kClusterSize, e = std::min(n, b + Surface::kClusterSize);
    bool skip = zc - (R6 * kx[k] + R7 * ky[k] + R8 * kz[k]) + kr[k] <= 0.0;
    if (!Rotating && !skip && kc[k] > 0.0) {
      const double cphi = ax[k] * u0 + ay[k] * u1 + az[k] * u2;
      if (cphi < kc[k]) {  // the motion lies outside the cone
        const double sphi = std::sqrt(std::max(0.0, 1.0 - cphi * cphi));
        skip = cphi * kc[k] + sphi * ks[k] + 1e-9 < lo;
      }
    }
    if (skip) continue;
    // Wholly candidate: every member submerged (centre depth - radius > 0, so each d > 0 >
    // -rho) and, translating, leading (the smallest n . u over the cone, cos(phi + theta)
    // with phi, theta < 90 deg, above the threshold with the same margin): the whole cluster,
    // with no per-element test.
    bool all = zc - (R6 * kx[k] + R7 * ky[k] + R8 * kz[k]) - kr[k] > 0.0;
    if (!Rotating && all) {
      const double cphi = ax[k] * u0 + ay[k] * u1 + az[k] * u2;
      const double sphi = std::sqrt(std::max(0.0, 1.0 - cphi * cphi));
      all = kc[k] > 0.0 && cphi > 0.0 && cphi * kc[k] - sphi * ks[k] - 1e-9 > lo;
    }
    // Otherwise the span from the first to the last candidate of the cluster (the kernel
    // masks the others): min/max reductions, no per-element output.
    std::size_t first = b, last = e;
    if (!all) {
      first = e, last = b;
#pragma omp simd reduction(min : first) reduction(max : last)
      for (std::size_t i = b; i < e; ++i) {
        const double d = zc - (R6 * cxa[i] + R7 * cya[i] + R8 * cza[i]);
        const double ndv = nxa[i] * u0 + nya[i] * u1 + nza[i] * u2;
        const bool lead = Rotating || (Inclusive ? ndv >= -2 * kLeadTolerance : ndv > 0.5 * kLeadTolerance);
        const bool cand = d > -rho[i] && lead;
        first = std::min(first, cand ? i : e);
        last = std::max(last, cand ? i + 1 : b);
      }
      if (first >= last) continue;
    }
    if (runs > 0 && run_end[runs - 1] == first) {
      run_end[runs - 1] = last;  // continues the previous cluster's span
    } else {
      run_begin[runs] = first;
      run_end[runs] = last;
      ++runs;
    }
  }
  return runs;
}

template <class Law, bool Rotating, bool Store>
void sweep(const Surface& S, const Law& law, const Frame& f, std::size_t begin, std::size_t end, double* depth,
           double* fxo, double* fyo, double* fzo, Sums& out) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double *Aa = S.area(), *rho = S.radius();
  const double *Jxx = S.jxx(), *Jyy = S.jyy(), *Jzz = S.jzz(), *Jxy = S.jxy(), *Jyz = S.jyz(), *Jzx = S.jzx();
  const double R0 = f.R[0], R1 = f.R[1], R2 = f.R[2], R3 = f.R[3], R4 = f.R[4], R5 = f.R[5], R6 = f.R[6],
               R7 = f.R[7], R8 = f.R[8];
  const double px = f.p[0], py = f.p[1], pz = f.p[2], h = f.h, floor2 = f.floor2;
  const double qx = f.q[0], qy = f.q[1], qz = f.q[2];
  const double v0 = f.v[0], v1 = f.v[1], v2 = f.v[2], w0 = f.w[0], w1 = f.w[1], w2 = f.w[2];
  double Fx = 0, Fy = 0, Fz = 0, Mx = 0, My = 0, Mz = 0;
  std::int64_t lead_n = 0, outside_n = 0, slow_n = 0;  // 64-bit: see PlateTable3D::at_diamond
  std::size_t cross_lo = end, cross_hi = begin;  // the span of elements near the surface
#pragma omp simd reduction(+ : Fx, Fy, Fz, Mx, My, Mz, lead_n, outside_n, slow_n) reduction(min : cross_lo) \
    reduction(max : cross_hi)
  for (std::size_t i = begin; i < end; ++i) {
    const double bx = nxa[i], by = nya[i], bz = nza[i];
    const double nx = R0 * bx + R1 * by + R2 * bz, ny = R3 * bx + R4 * by + R5 * bz, nz = R6 * bx + R7 * by + R8 * bz;
    const double ax = cxa[i], ay = cya[i], az = cza[i];
    const double rx = R0 * ax + R1 * ay + R2 * az, ry = R3 * ax + R4 * ay + R5 * az, rz = R6 * ax + R7 * ay + R8 * az;
    const double d = h - (rz + pz);
    depth[i] = d;
    double ux = v0, uy = v1, uz = v2;
    if (Rotating) {
      ux += w1 * rz - w2 * ry;
      uy += w2 * rx - w0 * rz;
      uz += w0 * ry - w1 * rx;
    }
    const double sp2 = ux * ux + uy * uy + uz * uz;
    const bool moving = sp2 > floor2;
    const double is = moving ? 1.0 / std::sqrt(moving ? sp2 : 1.0) : 0.0;
    const double vx = ux * is, vy = uy * is, vz = uz * is;
    const double ndv = nx * vx + ny * vy + nz * vz;
    const bool lead = moving && leads<Law>(ndv);
    const bool full = d >= rho[i];
    const Stress3 k = law.stress(nx, ny, nz, vx, vy, vz);
    const bool on = lead && full;
    const double wgt = Aa[i] * d;
    const double fx = on ? wgt * k.x : 0.0, fy = on ? wgt * k.y : 0.0, fz = on ? wgt * k.z : 0.0;
    // Lever arm of the depth-weighted load: int (r - q) d dA = A d (c - q) - R J_B R^T z_hat.
    const double jx = Jxx[i] * R6 + Jxy[i] * R7 + Jzx[i] * R8;
    const double jy = Jxy[i] * R6 + Jyy[i] * R7 + Jyz[i] * R8;
    const double jz = Jzx[i] * R6 + Jyz[i] * R7 + Jzz[i] * R8;
    const double Jwx = R0 * jx + R1 * jy + R2 * jz, Jwy = R3 * jx + R4 * jy + R5 * jz, Jwz = R6 * jx + R7 * jy + R8 * jz;
    const double mx = on ? wgt * (rx + px - qx) - Jwx : 0.0;
    const double my = on ? wgt * (ry + py - qy) - Jwy : 0.0;
    const double mz = on ? wgt * (rz + pz - qz) - Jwz : 0.0;
    Fx += fx;
    Fy += fy;
    Fz += fz;
    Mx += my * k.z - mz * k.y;
    My += mz * k.x - mx * k.z;
    Mz += mx * k.y - my * k.x;
    const std::int64_t on_n = on ? 1 : 0;
    lead_n += on_n;
    const bool near = std::abs(d) < rho[i];
    // plain selects: std::min's reference arguments would make the temporaries lane arrays
    cross_lo = near && i < cross_lo ? i : cross_lo;
    cross_hi = near && i + 1 > cross_hi ? i + 1 : cross_hi;
    slow_n += (!moving && d > -rho[i]) ? 1 : 0;
    if (Law::horizontal_only) outside_n += std::abs(vz) > 1e-9 ? on_n : 0;  // no bool && bool: see below
    if (Store) {
      fxo[i] = fx;
      fyo[i] = fy;
      fzo[i] = fz;
    }
  }
  out.F[0] += Fx;
  out.F[1] += Fy;
  out.F[2] += Fz;
  out.M[0] += Mx;
  out.M[1] += My;
  out.M[2] += Mz;
  out.leading += static_cast<int>(lead_n);
  out.outside += static_cast<int>(outside_n);
  out.slow += static_cast<int>(slow_n);
  // Elements cut by the free surface (|depth| < rho): exact clip, scalar and rare; the scan
  // covers only the span where they are (none when the body does not reach the surface).
  for (std::size_t i = cross_lo; i < cross_hi; ++i)
    if (std::abs(depth[i]) < rho[i]) clip_element(S, law, f, i, out, fxo, fyo, fzo);
}

// The plate table translating: every element's stress lies in the plane of u (the unit
// horizontal velocity, one for all elements) and z, k_i = a_i u + b_i z with (a_i, b_i) from
// PlateTable3D::in_plane. So the whole sum is taken in the body frame with scalar weights:
//   F = u sum w_i a_i + z sum w_i b_i,                      w_i = A_i d_i,
//   M = R [S_a x u_B + S_b x z_B] + (p - q) x F,  S_a = sum a_i l_i,  l_i = w_i c_i - J_i z_B,
// (l_i is the body-frame lever of the depth-weighted load; docs/model.md section 8), and no
// normal, centroid or second moment is rotated per element. Same candidates and the same
// surface clip as sweep().
struct PlanarSums {
  double Wa = 0, Wb = 0, Sa[3] = {0, 0, 0}, Sb[3] = {0, 0, 0};
};

// 256-bit vectors for this kernel (when the build enables AVX-512): it is bound by its four
// table gathers per element, and on the AMD Zen 4 of the benchmark machine 4-wide gathers are
// cheaper per element than 8-wide ones (about 10% on the whole call; the other kernels, bound
// by arithmetic, are faster 8 wide). docs/performance.md has the measurement.
#if defined(__GNUC__) && !defined(__clang__)
#define GRFT_GATHER_BOUND __attribute__((target("prefer-vector-width=256")))
#else
#define GRFT_GATHER_BOUND
#endif

template <bool Store>
GRFT_GATHER_BOUND void sweep_planar(const Surface& S, const PlateTable3D& law, const Frame& f, const double* uW, const double* uB,
                  const double* vB, std::size_t begin, std::size_t end, double* depth, double* fxo, double* fyo,
                  double* fzo, Sums& out, PlanarSums& ps) {
  const double *cxa = S.cx(), *cya = S.cy(), *cza = S.cz(), *nxa = S.nx(), *nya = S.ny(), *nza = S.nz();
  const double *Aa = S.area(), *rho = S.radius();
  const double *Jxx = S.jxx(), *Jyy = S.jyy(), *Jzz = S.jzz(), *Jxy = S.jxy(), *Jyz = S.jyz(), *Jzx = S.jzx();
  const double z0 = f.R[6], z1 = f.R[7], z2 = f.R[8];  // z in the body frame
  const double u0 = uB[0], u1 = uB[1], u2 = uB[2], w0 = vB[0], w1 = vB[1], w2 = vB[2];
  const double zc = f.h - f.p[2], vz = f.v[2];  // moving: evaluate() returned earlier at rest
  const bool vertical = std::abs(vz) > 1e-9 * std::sqrt(f.v[0] * f.v[0] + f.v[1] * f.v[1] + f.v[2] * f.v[2]);
  double Wa = 0, Wb = 0, Sa0 = 0, Sa1 = 0, Sa2 = 0, Sb0 = 0, Sb1 = 0, Sb2 = 0;
  std::int64_t lead_n = 0;  // 64-bit: see PlateTable3D::at_diamond
  std::size_t cross_lo = end, cross_hi = begin;  // the span of elements near the surface
#pragma omp simd reduction(+ : Wa, Wb, Sa0, Sa1, Sa2, Sb0, Sb1, Sb2, lead_n) reduction(min : cross_lo) \
    reduction(max : cross_hi)
  for (std::size_t i = begin; i < end; ++i) {
    const double bx = nxa[i], by = nya[i], bz = nza[i], cx = cxa[i], cy = cya[i], cz = cza[i];
    const double d = zc - (z0 * cx + z1 * cy + z2 * cz);
    depth[i] = d;
    const double a = bx * u0 + by * u1 + bz * u2, nz = bx * z0 + by * z1 + bz * z2;
    const double ndv = bx * w0 + by * w1 + bz * w2;
    // Leading and wholly below the clip band, as a 0/1 double: "bool && bool" here makes GCC
    // choose byte-wide vectors (factor 64) and give the loop up.
    const double on = (leads<PlateTable3D>(ndv) ? 1.0 : 0.0) * (d >= rho[i] ? 1.0 : 0.0);
    const PlateTable3D::Pair<double> k = law.in_plane(a, nz);
    const double wgt = on * (Aa[i] * d);
    const double ka = on * k.f, kb = on * k.z;
    const double jx = Jxx[i] * z0 + Jxy[i] * z1 + Jzx[i] * z2;
    const double jy = Jxy[i] * z0 + Jyy[i] * z1 + Jyz[i] * z2;
    const double jz = Jzx[i] * z0 + Jyz[i] * z1 + Jzz[i] * z2;
    const double lx = wgt * cx - jx, ly = wgt * cy - jy, lz = wgt * cz - jz;
    Wa += wgt * ka;
    Wb += wgt * kb;
    Sa0 += ka * lx;
    Sa1 += ka * ly;
    Sa2 += ka * lz;
    Sb0 += kb * lx;
    Sb1 += kb * ly;
    Sb2 += kb * lz;
    lead_n += on > 0.0 ? 1 : 0;
    const bool near = std::abs(d) < rho[i];
    // plain selects: std::min's reference arguments would make the temporaries lane arrays
    cross_lo = near && i < cross_lo ? i : cross_lo;
    cross_hi = near && i + 1 > cross_hi ? i + 1 : cross_hi;
    if (Store) {
      fxo[i] = wgt * ka * uW[0];
      fyo[i] = wgt * ka * uW[1];
      fzo[i] = wgt * kb;
    }
  }
  ps.Wa += Wa;
  ps.Wb += Wb;
  ps.Sa[0] += Sa0;
  ps.Sa[1] += Sa1;
  ps.Sa[2] += Sa2;
  ps.Sb[0] += Sb0;
  ps.Sb[1] += Sb1;
  ps.Sb[2] += Sb2;
  out.leading += static_cast<int>(lead_n);
  if (vertical) out.outside += static_cast<int>(lead_n);
  for (std::size_t i = cross_lo; i < cross_hi; ++i)
    if (std::abs(depth[i]) < rho[i]) clip_element(S, law, f, i, out, fxo, fyo, fzo);
}

// Adds the body-frame planar sums to the world wrench.
void add_planar(const Frame& f, const double* uW, const double* uB, const PlanarSums& ps, Sums& s) {
  const double F[3] = {ps.Wa * uW[0], ps.Wa * uW[1], ps.Wb};
  const double* z = f.R + 6;
  // m_B = S_a x u_B + S_b x z_B
  const double m[3] = {ps.Sa[1] * uB[2] - ps.Sa[2] * uB[1] + ps.Sb[1] * z[2] - ps.Sb[2] * z[1],
                       ps.Sa[2] * uB[0] - ps.Sa[0] * uB[2] + ps.Sb[2] * z[0] - ps.Sb[0] * z[2],
                       ps.Sa[0] * uB[1] - ps.Sa[1] * uB[0] + ps.Sb[0] * z[1] - ps.Sb[1] * z[0]};
  const double* R = f.R;
  const double pq[3] = {f.p[0] - f.q[0], f.p[1] - f.q[1], f.p[2] - f.q[2]};
  for (int r = 0; r < 3; ++r) s.F[r] += F[r];
  s.M[0] += R[0] * m[0] + R[1] * m[1] + R[2] * m[2] + pq[1] * F[2] - pq[2] * F[1];
  s.M[1] += R[3] * m[0] + R[4] * m[1] + R[5] * m[2] + pq[2] * F[0] - pq[0] * F[2];
  s.M[2] += R[6] * m[0] + R[7] * m[1] + R[8] * m[2] + pq[0] * F[1] - pq[1] * F[0];
}

bool finite3(const Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Wrench3D Evaluator::evaluate(const Pose& X, const Twist& V, const EvalOptions& opt, Workspace& ws) const noexcept {
  Wrench3D w;
  const Vector3d q = opt.moment_point.value_or(X.p_WB);
  w.point = q;
  bool ok = std::isfinite(opt.surface_z) && finite3(X.p_WB) && finite3(V.v_WB) && finite3(V.w_WB) && finite3(q) &&
            std::isfinite(opt.speed_floor) && X.R_WB.allFinite() && ws.depth_.size() == surface_->size();
  if (!ok) {
    w.flags |= kNonFiniteInput;
    return w;
  }
  // A controller may pass a drifted or garbage matrix: the laws assume unit normals.
  const Eigen::Matrix3d RtR = X.R_WB.transpose() * X.R_WB;
  if (!((RtR - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6) || !(X.R_WB.determinant() > 0.0)) {
    w.flags |= kBadRotation;
    return w;
  }
  Frame f;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.R[3 * r + c] = X.R_WB(r, c);
  for (int k = 0; k < 3; ++k) {
    f.p[k] = X.p_WB[k];
    f.v[k] = V.v_WB[k];
    f.w[k] = V.w_WB[k];
    f.q[k] = q[k];
  }
  f.h = opt.surface_z;
  f.floor2 = opt.speed_floor * opt.speed_floor;
  const bool rotating = V.w_WB.squaredNorm() > 0.0;
  f.rotating = rotating;
  {
    const double sp = std::sqrt(f.v[0] * f.v[0] + f.v[1] * f.v[1] + f.v[2] * f.v[2]);
    for (int k = 0; k < 3; ++k) f.vhat[k] = sp > 0.0 ? f.v[k] / sp : 0.0;
  }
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
  double u_B[3] = {0, 0, 0};
  const double vv = V.v_WB.norm();
  if (vv > 0.0)
    for (int k = 0; k < 3; ++k) u_B[k] = (X.R_WB(0, k) * V.v_WB[0] + X.R_WB(1, k) * V.v_WB[1] + X.R_WB(2, k) * V.v_WB[2]) / vv;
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
        const std::size_t runs = rotating
                                     ? classify<L::inclusive, true>(*surface_, f, u_B, ws.run_begin_.data(), ws.run_end_.data())
                                     : classify<L::inclusive, false>(*surface_, f, u_B, ws.run_begin_.data(), ws.run_end_.data());
        if constexpr (std::is_same_v<L, PlateTable3D>) {
          if (!rotating) {
            // u: the unit horizontal velocity (zero for a vertical motion, as in the law).
            const double vh = std::hypot(f.v[0], f.v[1]);
            const double uW[3] = {vh > 0 ? f.v[0] / vh : 0.0, vh > 0 ? f.v[1] / vh : 0.0, 0.0};
            double uB[3];
            for (int k = 0; k < 3; ++k) uB[k] = X.R_WB(0, k) * uW[0] + X.R_WB(1, k) * uW[1];
            PlanarSums ps;
            for (std::size_t r = 0; r < runs; ++r) {
              const std::size_t b = ws.run_begin_[r], e = ws.run_end_[r];
              if (store) sweep_planar<true>(*surface_, law, f, uW, uB, u_B, b, e, ws.depth_.data(), fx, fy, fz, s, ps);
              else sweep_planar<false>(*surface_, law, f, uW, uB, u_B, b, e, ws.depth_.data(), nullptr, nullptr, nullptr, s, ps);
            }
            add_planar(f, uW, uB, ps, s);
            return;
          }
        }
        for (std::size_t r = 0; r < runs; ++r) {
          const std::size_t b = ws.run_begin_[r], e = ws.run_end_[r];
          if (rotating) {
            if (store) sweep<L, true, true>(*surface_, law, f, b, e, ws.depth_.data(), fx, fy, fz, s);
            else sweep<L, true, false>(*surface_, law, f, b, e, ws.depth_.data(), nullptr, nullptr, nullptr, s);
          } else {
            if (store) sweep<L, false, true>(*surface_, law, f, b, e, ws.depth_.data(), fx, fy, fz, s);
            else sweep<L, false, false>(*surface_, law, f, b, e, ws.depth_.data(), nullptr, nullptr, nullptr, s);
          }
        }
      },
      medium_);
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
  return w;
}

void Evaluator::evaluate_batch(const Pose* X, const Twist* V, std::size_t n, const EvalOptions& opt,
                               Wrench3D* out) const {
  tbb::enumerable_thread_specific<Workspace> scratch([this] { return make_workspace(false); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
    Workspace& ws = scratch.local();
    for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = evaluate(X[i], V[i], opt, ws);
  });
}

}  // namespace grft
