// The DEM world's pair loop and its laws (Hertz or Hooke, regularised Coulomb or the history
// spring, rolling resistance), vectorised, and the history springs on the bodies.
#include "grft/dem/world.hpp"

#include <Eigen/Geometry>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/plane/section.hpp"
#include "world_impl.hpp"

namespace grft::dem {

namespace {
// The history spring of one contact (contact.hpp): turn xi onto the tangent plane (normal n),
// advance it by the slip velocity v_t over dt, F_t = -(kt xi + gt v_t), capped at `cap` = mu F_n
// (then xi is reset to give exactly the capped force). Branch-free, for the vector loop.
inline __attribute__((always_inline)) void history_spring(double& hx, double& hy, double& hz, double nx, double ny,
                                                          double nz, double vx, double vy, double vz, double kt,
                                                          double gt, double cap, double dt, double& fx, double& fy,
                                                          double& fz) {
  const double hn = hx * nx + hy * ny + hz * nz;
  hx = hx - hn * nx + vx * dt;
  hy = hy - hn * ny + vy * dt;
  hz = hz - hn * nz + vz * dt;
  fx = -(kt * hx + gt * vx);
  fy = -(kt * hy + gt * vy);
  fz = -(kt * hz + gt * vz);
  const double f2 = fx * fx + fy * fy + fz * fz;
  const bool slip = f2 > cap * cap;
  const double scale = slip ? cap / std::sqrt(f2 > 0.0 ? f2 : 1.0) : 1.0;
  fx *= scale;
  fy *= scale;
  fz *= scale;
  const double ikt = kt > 0.0 ? 1.0 / kt : 0.0;
  hx = slip ? -(fx + gt * vx) * ikt : hx;
  hy = slip ? -(fy + gt * vy) * ikt : hy;
  hz = slip ? -(fz + gt * vz) * ikt : hz;
}
}  // namespace

// The tangential force on grain i (id `id`) at an intruder contact under the history law:
// the spring its grain had at the last step with the nearest normal (within kMergeAngle; else a
// new spring), advanced by the slip (vx, vy, vz) over the step and capped at `cap`, stored for
// the next step when the springs advance.
Eigen::Vector3d World::body_spring(std::int32_t id, double nx, double ny, double nz, double vx, double vy, double vz,
                                   double kt, double gt, double cap) {
  Impl& w = *impl_;
  const auto first = std::lower_bound(w.bsp_prev.begin(), w.bsp_prev.end(), id,
                                      [](const Impl::BodySpring& b, std::int32_t v) { return b.id < v; });
  double hx = 0.0, hy = 0.0, hz = 0.0, best = std::cos(kMergeAngle);
  for (auto it = first; it != w.bsp_prev.end() && it->id == id; ++it) {
    const double c = it->nx * nx + it->ny * ny + it->nz * nz;
    if (c > best) {
      best = c;
      hx = it->hx; hy = it->hy; hz = it->hz;
    }
  }
  double fx, fy, fz;
  history_spring(hx, hy, hz, nx, ny, nz, vx, vy, vz, kt, gt, cap, dt_, fx, fy, fz);
  if (w.advance_springs)
    w.bsp_cur.push_back({id, static_cast<std::int32_t>(w.bsp_cur.size()), nx, ny, nz, hx, hy, hz});
  return {fx, fy, fz};
}

// At the end of a step's intruder contacts: this step's springs become the last step's.
void World::advance_body_springs() {
  Impl& w = *impl_;
  if (!w.advance_springs) return;
  std::sort(w.bsp_cur.begin(), w.bsp_cur.end(), [](const Impl::BodySpring& a, const Impl::BodySpring& b) {
    return a.id != b.id ? a.id < b.id : a.order < b.order;
  });
  w.bsp_prev.swap(w.bsp_cur);
  w.bsp_cur.clear();
}

// The pair loop, two ways. Both walk the half Verlet list of thread t's grains in the same
// order and give the same forces to rounding (tests/dem/test_world.cpp compares them).
//   reference: one pair at a time, skipping the entries not in contact.
//   tiled (what step() runs): the entries of a run of grains (at most kTile of them) go
//     through a vectorised pass that computes every entry's force on i and its torque factor
//     n x F_t, branch-free (an entry not in contact gets zeros), into the thread's tile; a
//     scalar pass then adds them to i (in registers) and to j (in the thread's buffer).
//     The pass's square roots and division run 8 wide (AVX-512) or 4 wide (AVX2).
void World::pair_forces(int t, bool reference) {
  const bool material = law_.material(), rolling = law_.mu_roll > 0.0;
  if (law_.history) {
    if (rolling)
      material ? pair_forces_law<true, true, true>(t, reference) : pair_forces_law<false, true, true>(t, reference);
    else
      material ? pair_forces_law<true, true, false>(t, reference) : pair_forces_law<false, true, false>(t, reference);
  } else {
    if (rolling)
      material ? pair_forces_law<true, false, true>(t, reference) : pair_forces_law<false, false, true>(t, reference);
    else
      material ? pair_forces_law<true, false, false>(t, reference) : pair_forces_law<false, false, false>(t, reference);
  }
}

// kMaterial: each pair's Hertz stiffness (4/3) E* sqrt(R*) (contact.hpp); else the paper's k.
// kHistory: the tangential history spring with its Coulomb cap; else the paper's regularised
// Coulomb. kRolling: rolling resistance between grains (contact.hpp, ContactLaw::mu_roll), a
// torque -mu_r R*^2 F_e w_t / max(R* |w_t|, v_reg) on i (w_t the relative spin w_i - w_j off
// the normal, F_e the elastic normal force), its opposite on j. The paper's law (false, false,
// false) has none of their terms.
template <bool kMaterial, bool kHistory, bool kRolling>
void World::pair_forces_law(int t, bool reference) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const double ly = box_.ly;
  const double k = law_.k, gn = law_.gn, mu = law_.mu_pp, vreg = law_.slip_speed;
  const double kE = law_.e_star_43(false);
  const double ktr = law_.tangent_factor() * law_.tangential_ratio, dt = dt_, mr = law_.mu_roll;
  // The Hookean law has no delta^{1/2} under its normal law (contact.hpp): s = sqrt(delta) sa + sb,
  // exactly sqrt(delta) for Hertz (sa = 1, sb = 0) and 1 for Hooke, arithmetic that keeps the
  // loops below vectorised (a select on the law does not).
  const double sa = law_.hooke ? 0.0 : 1.0, sb = 1.0 - sa;
  double* HX = w.hx.data(); double* HY = w.hy.data(); double* HZ = w.hz.data();
  const bool adv = w.advance_springs;
  const double* X = g_.x.data(); const double* Y = g_.y.data(); const double* Z = g_.z.data();
  const double* VX = g_.vx.data(); const double* VY = g_.vy.data(); const double* VZ = g_.vz.data();
  const double* WX = g_.wx.data(); const double* WY = g_.wy.data(); const double* WZ = g_.wz.data();
  const double* R = g_.r.data();
  const bool extra = t < 0;  // the extra pairs of woken grains, into xb (extra_forces)
  const std::int32_t* start = w.nb_start.data();
  const std::int32_t* NI = w.nb_i.data();
  const std::int32_t* NJ = extra ? w.ex_j.data() : w.nb_j.data();
  const std::int8_t* SH = extra ? w.ex_shift.data() : w.nb_shift.data();
  double* b = extra ? w.xb.data() : w.buf[t].data();
  if (!extra)
    for (int c = 0; c < 6; ++c) std::fill(b + c * n + w.ranges[t], b + c * n + w.written_hi[t], 0.0);
  double* bfx = b; double* bfy = b + n; double* bfz = b + 2 * n;
  double* btx = b + 3 * n; double* bty = b + 4 * n; double* btz = b + 5 * n;
  double dmax = 0.0;
  // One grain's entries [qa, qb), one pair at a time (the reference loop; also the tiled loop's
  // path for a grain with more entries than a tile holds, as a large grain among small ones may
  // have, and the extra pairs' loop).
  auto scalar_grain = [&](std::int32_t i, std::int32_t qa, std::int32_t qb) {
    const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
    const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
    const double wxi = WX[i], wyi = WY[i], wzi = WZ[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::int32_t q = qa; q < qb; ++q) {
      const std::int32_t j = NJ[q];
      const double dx = X[j] - xi, dy = Y[j] + SH[q] * ly - yi, dz = Z[j] - zi;
      const double rs = ri + R[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rs * rs) {
        if constexpr (kHistory) if (adv) HX[q] = HY[q] = HZ[q] = 0.0;  // out of contact: the spring is gone
        continue;
      }
      const double d = std::sqrt(d2);
      const double delta = rs - d;
      const double inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;  // from i to j
      // Relative velocity of i's surface w.r.t. j's at the contact: v_i - v_j + (r_i w_i + r_j w_j) x n.
      const double ax = ri * wxi + R[j] * WX[j], ay = ri * wyi + R[j] * WY[j], az = ri * wzi + R[j] * WZ[j];
      const double ux = vxi - VX[j] + (ay * nz - az * ny);
      const double uy = vyi - VY[j] + (az * nx - ax * nz);
      const double uz = vzi - VZ[j] + (ax * ny - ay * nx);
      const double ddot = ux * nx + uy * ny + uz * nz;  // overlap rate
      const double s = std::sqrt(delta) * sa + sb;
      const double kij = kMaterial ? kE * std::sqrt(ri * R[j] / rs) : k;
      double fn = (kij * delta + gn * ddot) * s;
      fn = fn > 0.0 ? fn : 0.0;
      const double tx_ = ux - ddot * nx, ty_ = uy - ddot * ny, tz_ = uz - ddot * nz;
      double ftx, fty, ftz;  // tangential force on i
      if constexpr (kHistory) {
        double hx = HX[q], hy = HY[q], hz = HZ[q];
        history_spring(hx, hy, hz, nx, ny, nz, tx_, ty_, tz_, ktr * kij * s, gn * s, mu * fn, dt, ftx, fty, ftz);
        if (adv) {
          HX[q] = hx; HY[q] = hy; HZ[q] = hz;
        }
      } else {
        const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
        const double c = mu * fn / (vt > vreg ? vt : vreg);
        ftx = -c * tx_; fty = -c * ty_; ftz = -c * tz_;
      }
      const double Fx = -fn * nx + ftx, Fy = -fn * ny + fty, Fz = -fn * nz + ftz;
      fxi += Fx; fyi += Fy; fzi += Fz;
      bfx[j] -= Fx; bfy[j] -= Fy; bfz[j] -= Fz;
      // Torque n x F_t, times r_i on i and r_j on j.
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      txi += ri * cx; tyi += ri * cy; tzi += ri * cz;
      btx[j] += R[j] * cx; bty[j] += R[j] * cy; btz[j] += R[j] * cz;
      if constexpr (kRolling) {
        const double rstar = ri * R[j] / rs, fe = kij * delta * s;
        const double ox = wxi - WX[j], oy = wyi - WY[j], oz = wzi - WZ[j];
        const double on = ox * nx + oy * ny + oz * nz;
        const double wtx = ox - on * nx, wty = oy - on * ny, wtz = oz - on * nz;
        const double wt = std::sqrt(wtx * wtx + wty * wty + wtz * wtz) * rstar;  // the rolling speed
        const double c = mr * rstar * rstar * fe / (wt > vreg ? wt : vreg);
        txi -= c * wtx; tyi -= c * wty; tzi -= c * wtz;
        btx[j] += c * wtx; bty[j] += c * wty; btz[j] += c * wtz;
      }
      dmax = delta > dmax ? delta : dmax;
    }
    bfx[i] += fxi; bfy[i] += fyi; bfz[i] += fzi;
    btx[i] += txi; bty[i] += tyi; btz[i] += tzi;
  };
  if (extra) {
    for (std::size_t s = 0; s < w.seg_i.size(); ++s) scalar_grain(w.seg_i[s], w.seg_start[s], w.seg_start[s + 1]);
    w.extra_max_overlap = dmax;
    return;
  }
  const std::int32_t r0 = w.ranges[t], r1 = w.ranges[t + 1];
  if (reference) {
    for (std::int32_t i = r0; i < r1; ++i) scalar_grain(i, start[i], start[i + 1]);
    w.thread_max_overlap[t] = dmax;
    return;
  }
  Impl::Tile& tile = w.tiles[t];
  // Pass 1 of a run of entries [qa, qb): the entries whose grains touch, packed in list order
  // into the tile (i, j, entry, separation and its square, both radii, i's velocity and spin);
  // returns their count. A third of a dense bed's entries are within the skin but not in
  // contact: the law's arithmetic skips them. Lanes past qb (the list's padding or the next
  // grains' entries) are masked: they read no grain and are never packed.
  auto touching_entries = [&](std::int32_t qa, std::int32_t qb,
                              Impl::Tile& tl) __attribute__((always_inline)) -> std::int32_t {
    std::int32_t m = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
    const __m512d vly = _mm512_set1_pd(ly);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const std::int32_t nn = static_cast<std::int32_t>(n);
    // (masked, from zeros: GCC 12 warns of the unmasked form's undefined source)
    auto gather = [](__mmask8 km, __m256i idx, const double* base) __attribute__((always_inline)) {
      return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), km, idx, base, 8);
    };
    auto store = [](double* to, __mmask8 km, __m512d v) __attribute__((always_inline)) {
      _mm512_storeu_pd(to, _mm512_maskz_compress_pd(km, v));
    };
    for (std::int32_t q = qa; q < qb; q += Impl::kLanes) {
      const std::int32_t nlive = std::min(Impl::kLanes, qb - q);
      const __mmask8 live = __mmask8((1u << nlive) - 1u);
      const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(NI + q));
      const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(NJ + q));
      // The i of a vector's entries are a few consecutive grains (the list is grouped by i): two
      // aligned-free loads and a permute read them, instead of a gather, when they span fewer
      // than 16 grains (masked past the last grain); else a gather.
      const std::int32_t i0 = NI[q], span = NI[q + nlive - 1] - i0;
      const __m512i rel = _mm512_maskz_cvtepi32_epi64(0xFF, _mm256_sub_epi32(vi, _mm256_set1_epi32(i0)));
      const __mmask8 lo_k = nn - i0 >= 8 ? __mmask8(0xFF) : __mmask8((1u << (nn - i0)) - 1u);
      const __mmask8 hi_k = nn - i0 >= 16  ? __mmask8(0xFF)
                            : nn - i0 <= 8 ? __mmask8(0)
                                           : __mmask8((1u << (nn - i0 - 8)) - 1u);
      const bool near = span < 16;
      auto at_i = [&](const double* A) __attribute__((always_inline)) {
        return near ? _mm512_permutex2var_pd(_mm512_maskz_loadu_pd(lo_k, A + i0), rel,
                                             _mm512_maskz_loadu_pd(hi_k, A + i0 + 8))
                    : gather(live, vi, A);
      };
      const __m512d sh = _mm512_cvtepi64_pd(
          _mm512_maskz_cvtepi8_epi64(0xFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(SH + q))));
      const __m512d dx = _mm512_sub_pd(gather(live, vj, X), at_i(X));
      const __m512d dy = _mm512_sub_pd(_mm512_add_pd(gather(live, vj, Y), _mm512_mul_pd(sh, vly)), at_i(Y));
      const __m512d dz = _mm512_sub_pd(gather(live, vj, Z), at_i(Z));
      const __m512d ri = at_i(R), rj = gather(live, vj, R);
      const __m512d rs = _mm512_add_pd(ri, rj);
      const __m512d d2 =
          _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __mmask8 touch = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
      if (touch == 0) continue;
      store(tl.gx + m, touch, dx);
      store(tl.gy + m, touch, dy);
      store(tl.gz + m, touch, dz);
      store(tl.g2 + m, touch, d2);
      store(tl.ri + m, touch, ri); store(tl.rj + m, touch, rj);
      store(tl.vx + m, touch, at_i(VX)); store(tl.vy + m, touch, at_i(VY)); store(tl.vz + m, touch, at_i(VZ));
      store(tl.wx + m, touch, at_i(WX)); store(tl.wy + m, touch, at_i(WY)); store(tl.wz + m, touch, at_i(WZ));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.ci + m), _mm256_maskz_compress_epi32(touch, vi));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.cj + m), _mm256_maskz_compress_epi32(touch, vj));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.cq + m),
                          _mm256_maskz_compress_epi32(touch, _mm256_add_epi32(_mm256_set1_epi32(q), lane)));
      m += static_cast<std::int32_t>(__builtin_popcount(touch));
    }
#else
    for (std::int32_t q = qa; q < qb; ++q) {  // branch-free: every entry is written, kept if it touches
      const std::int32_t i = NI[q], j = NJ[q];
      const double dx = X[j] - X[i], dy = (Y[j] + SH[q] * ly) - Y[i], dz = Z[j] - Z[i];
      const double rs = R[i] + R[j], d2 = (dx * dx + dy * dy) + dz * dz;
      tl.ci[m] = i; tl.cj[m] = j; tl.cq[m] = q;
      tl.gx[m] = dx; tl.gy[m] = dy; tl.gz[m] = dz; tl.g2[m] = d2;
      tl.ri[m] = R[i]; tl.rj[m] = R[j];
      tl.vx[m] = VX[i]; tl.vy[m] = VY[i]; tl.vz[m] = VZ[i];
      tl.wx[m] = WX[i]; tl.wy[m] = WY[i]; tl.wz[m] = WZ[i];
      m += d2 < rs * rs ? 1 : 0;
    }
#endif
    return m;
  };
  double* TFX = tile.fx; double* TFY = tile.fy; double* TFZ = tile.fz;
  double* TCX = tile.cx; double* TCY = tile.cy; double* TCZ = tile.cz;
  double* TJX = tile.jx; double* TJY = tile.jy; double* TJZ = tile.jz;
  double* TH[3] = {tile.hx, tile.hy, tile.hz};
  double* TMX = tile.mx; double* TMY = tile.my; double* TMZ = tile.mz;
  std::int32_t* CI = tile.ci; std::int32_t* CJ = tile.cj; std::int32_t* CQ = tile.cq;
  double* GX = tile.gx; double* GY = tile.gy; double* GZ = tile.gz; double* G2 = tile.g2;
  for (std::int32_t ia = r0; ia < r1;) {
    if (start[ia + 1] - start[ia] > Impl::kTile) {  // more entries than a tile: one at a time
      scalar_grain(ia, start[ia], start[ia + 1]);
      ++ia;
      continue;
    }
    // The run [ia, ib) of grains whose entries fit in a tile.
    const std::int32_t qa = start[ia];
    std::int32_t ib = ia + 1;
    while (ib < r1 && start[ib + 1] - qa <= Impl::kTile) ++ib;
    const std::int32_t qb = start[ib];
    // Pass 1: the entries in contact, in list order, with their separation (touching_entries).
    const std::int32_t m = touching_entries(qa, qb, tile);
    // Whole vectors only: the lanes past m are padded with a harmless entry (computed, ignored).
    const std::int32_t me = (m + Impl::kLanes - 1) / Impl::kLanes * Impl::kLanes;
    for (std::int32_t u = m; u < me; ++u) {
      CI[u] = CI[0]; CJ[u] = CJ[0]; CQ[u] = qa;
      GX[u] = 1.0; GY[u] = 0.0; GZ[u] = 0.0; G2[u] = 1.0;
      tile.ri[u] = tile.rj[u] = 0.25; tile.vx[u] = tile.vy[u] = tile.vz[u] = tile.wx[u] = tile.wy[u] = tile.wz[u] = 0.0;
    }
    // Pass 2: the law on the touching entries, vectorised; entry u's force on i and n x F_t.
#pragma omp simd reduction(max : dmax)
    for (std::int32_t u = 0; u < me; ++u) {
      const std::int32_t j = CJ[u];
      const double ri = tile.ri[u], rj = tile.rj[u];
      const double dx = GX[u], dy = GY[u], dz = GZ[u];
      const double rs = ri + rj;
      const double d = std::sqrt(G2[u]);
      const double delta = rs - d;
      const double inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
      const double ax = ri * tile.wx[u] + rj * WX[j], ay = ri * tile.wy[u] + rj * WY[j],
                   az = ri * tile.wz[u] + rj * WZ[j];
      const double ux = tile.vx[u] - VX[j] + (ay * nz - az * ny);
      const double uy = tile.vy[u] - VY[j] + (az * nx - ax * nz);
      const double uz = tile.vz[u] - VZ[j] + (ax * ny - ay * nx);
      const double ddot = ux * nx + uy * ny + uz * nz;
      const double s = std::sqrt(delta > 0.0 ? delta : 0.0) * sa + sb;
      const double kij = kMaterial ? kE * std::sqrt(ri * rj / rs) : k;
      double fn = (kij * delta + gn * ddot) * s;
      fn = fn > 0.0 ? fn : 0.0;
      const double tx_ = ux - ddot * nx, ty_ = uy - ddot * ny, tz_ = uz - ddot * nz;
      double ftx, fty, ftz;
      if constexpr (kHistory) {
        const std::int32_t qh = CQ[u];
        double hx = HX[qh], hy = HY[qh], hz = HZ[qh];
        history_spring(hx, hy, hz, nx, ny, nz, tx_, ty_, tz_, ktr * kij * s, gn * s, mu * fn, dt, ftx, fty, ftz);
        TH[0][u] = hx; TH[1][u] = hy; TH[2][u] = hz;
      } else {
        const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
        const double c = mu * fn / (vt > vreg ? vt : vreg);
        ftx = -c * tx_; fty = -c * ty_; ftz = -c * tz_;
      }
      TFX[u] = -fn * nx + ftx; TFY[u] = -fn * ny + fty; TFZ[u] = -fn * nz + ftz;
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      TCX[u] = cx; TCY[u] = cy; TCZ[u] = cz;
      TJX[u] = rj * cx; TJY[u] = rj * cy; TJZ[u] = rj * cz;
      if constexpr (kRolling) {
        const double rstar = ri * rj / rs, fe = kij * delta * s;
        const double ox = tile.wx[u] - WX[j], oy = tile.wy[u] - WY[j], oz = tile.wz[u] - WZ[j];
        const double on = ox * nx + oy * ny + oz * nz;
        const double wtx = ox - on * nx, wty = oy - on * ny, wtz = oz - on * nz;
        const double wt = std::sqrt(wtx * wtx + wty * wty + wtz * wtz) * rstar;
        const double c = mr * rstar * rstar * fe / (wt > vreg ? wt : vreg);
        TMX[u] = -c * wtx; TMY[u] = -c * wty; TMZ[u] = -c * wtz;
      }
      const double dl = u < m ? delta : 0.0;
      dmax = dl > dmax ? dl : dmax;
    }
    // Pass 3: add them to i (in registers) and j, in list order (an entry not in contact adds
    // nothing, so skipping it changes no sum). The history law's springs of the entries out of
    // contact are gone.
    if constexpr (kHistory) {
      if (adv) {
        for (std::int32_t q = qa; q < qb; ++q) HX[q] = HY[q] = HZ[q] = 0.0;
        for (std::int32_t u = 0; u < m; ++u) {
          const std::int32_t q = CQ[u];
          HX[q] = TH[0][u]; HY[q] = TH[1][u]; HZ[q] = TH[2][u];
        }
      }
    }
    std::int32_t u = 0;
    for (std::int32_t i = ia; i < ib && u < m; ++i) {
      if (CI[u] != i) continue;
      const double ri = R[i];
      double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
      for (; u < m && CI[u] == i; ++u) {
        const std::int32_t j = CJ[u];
        const double Fx = TFX[u], Fy = TFY[u], Fz = TFZ[u];
        fxi += Fx; fyi += Fy; fzi += Fz;
        bfx[j] -= Fx; bfy[j] -= Fy; bfz[j] -= Fz;
        txi += ri * TCX[u]; tyi += ri * TCY[u]; tzi += ri * TCZ[u];
        btx[j] += TJX[u]; bty[j] += TJY[u]; btz[j] += TJZ[u];
        if constexpr (kRolling) {
          txi += TMX[u]; tyi += TMY[u]; tzi += TMZ[u];
          btx[j] -= TMX[u]; bty[j] -= TMY[u]; btz[j] -= TMZ[u];
        }
      }
      bfx[i] += fxi; bfy[i] += fyi; bfz[i] += fzi;
      btx[i] += txi; bty[i] += tyi; btz[i] += tzi;
    }
    ia = ib;
  }
  w.thread_max_overlap[t] = dmax;
}

}  // namespace grft::dem
