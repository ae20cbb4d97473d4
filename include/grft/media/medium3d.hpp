#pragma once
/// \file media/medium3d.hpp
/// 3D resistive laws: the stress per unit depth (N/m^3) on a small leading element with unit
/// outward normal n and unit local velocity direction v (world frame, z up). Each law is a
/// concrete type with an inline, branch-light, trigonometry-free `stress()` so the evaluator's
/// loop vectorises; `Medium3D` is the std::variant visited once per evaluation.
///
/// Angle conventions of every published model are mapped in this file only; docs/model.md
/// section 8 states them.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include "grft/media/generic_table.hpp"
#include "grft/media/leading.hpp"
#include "grft/media/li2013.hpp"
#include "grft/media/plate_table.hpp"

#if defined(__GNUC__)
#define GRFT_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define GRFT_ALWAYS_INLINE inline
#endif

namespace grft {

namespace detail {
/// The index type of the tables' lookups on the hot path. 64-bit where the vector unit converts
/// doubles to 64-bit integers (AVX-512DQ: a 32-bit index there makes GCC vectorise the
/// evaluator's double loops 16 wide, two registers per value, and spill), 32-bit elsewhere
/// (AVX2 and SSE2 convert doubles to 32-bit integers only, and with a 64-bit index GCC leaves
/// every loop with a lookup scalar). The tables' sizes are far below 2^31. Values, not layouts,
/// depend on it: members stay 64-bit.
#if defined(__AVX512DQ__)
using LookupIndex = std::int64_t;
#else
using LookupIndex = std::int32_t;
#endif
/// The interval of a uniform table that t (in intervals from the first node, >= 0 or just
/// below: it truncates to 0) falls in, clamped to the last one, and the fraction f into it: every
/// lookup of the 3D laws, and the dual forms of the Jacobian (src/body/pose_jacobian_kernel.cpp).
struct Interval {
  LookupIndex i;
  double f;
};
GRFT_ALWAYS_INLINE Interval interval(double t, std::int64_t last) {
  const LookupIndex t0 = static_cast<LookupIndex>(t), l = static_cast<LookupIndex>(last), i = t0 < l ? t0 : l;
  return {i, t - static_cast<double>(i)};
}
}  // namespace detail

/// n . v tolerance for the leading test (docs/model.md): strict laws need n . v > tol, inclusive
/// laws n . v >= -tol. The same number as the 2D engine's kGrazingTolerance.
inline constexpr double kLeadTolerance = kGrazingTolerance;

/// A face with |n_z| at or below this counts as vertical (n_z = +0) wherever a law or the
/// evaluator decides by the sign of n_z: the 3D-RFT's fit (which jumps there), the generic
/// table's fold of beta, the underside weight. So the sign of a rounding residue (a turned
/// mesh's vertical face has |n_z| ~ 1e-16) cannot pick a side. The evaluator widens it per
/// element by the mesh's coordinate precision (Surface::slack).
inline constexpr double kVerticalTolerance = 1e-12;

/// Horizontal-only laws (the plate table): an element's motion counts as horizontal when
/// |v_z| <= kHorizontalTolerance |v| (0.57 degrees). Steeper motion is outside the table: such
/// a leading element feels nothing (it adds no force, and the evaluator counts it in
/// `outside_model` and sets kOutsideModel), so a foot pressed down gets a zero, flagged wrench,
/// never a plausible-looking one. Why 1e-2: on Li 2013's maps (the measured direction
/// dependence closest to the table's), tilting the motion by 0.01 rad moves the stress by 0.2-2.2%
/// of its size depending on the plate's angle, well inside the table's own error.
inline constexpr double kHorizontalTolerance = 1e-2;

/// A stress per unit depth (N/m^3), world frame; returned by value so the evaluator's
/// vectorised loop keeps it in registers. The laws are templates on the scalar: double on the
/// hot path, a forward-mode autodiff scalar in the gradient (gradient3d.hpp).
template <class T>
struct Stress3T {
  T x, y, z;
};
using Stress3 = Stress3T<double>;

namespace detail {
/// c ? a : b converted to T (an autodiff expression and a constant have different types).
template <class T, class A, class B>
GRFT_ALWAYS_INLINE T pick(bool c, const A& a, const B& b) {
  return c ? T(a) : T(b);
}
GRFT_ALWAYS_INLINE double sqrt0(double x) { return std::sqrt(x); }
/// sqrt whose derivative at 0 is taken as 0 (|n_h| of a vertical normal): defined for the
/// autodiff scalar in src/body/gradient3d.cpp, the only place it is used.
template <class T>
T sqrt0(const T& x);
}  // namespace detail

/// The paper's plate table for horizontal motion. Projection rule: the plane of motion is
/// spanned by u (the unit horizontal velocity) and z; the element's normal is split into its
/// in-plane part n_in = (n . u) u + n_z z and the part along u x z. The element acts as a plate
/// of area A |n_in| at the angle alpha of n_in (sin a = n.u / |n_in|, cos a = -n_z / |n_in|):
///   k = |n_in| (k_fwd(alpha) u + k_z(alpha) z),   (k_fwd, k_z) = table's (f_x, f_z) / d.
/// Exact for long rods (n in the plane); faces whose normal lies along u x z feel nothing. The
/// vertical velocity component is outside the table's scope: stress() ignores it, and the
/// evaluator gives elements moving more steeply than kHorizontalTolerance no force and counts
/// them (Wrench3D::outside_model).
/// Lookup without trigonometry or square roots: k/(s + |c|) is resampled from the table's
/// Steffen interpolant onto a uniform grid in the "diamond angle" p = s/(s + |c|) (c >= 0) or
/// 2 - s/(s + |c|) (c < 0), a monotone, rational function of alpha with bounded derivative
/// (its kink at alpha = 90 deg is a grid node), and interpolated linearly; |n_in| k is then
/// (a + |n_z|) times it.
class PlateTable3D {
 public:
  static constexpr bool inclusive = false;
  static constexpr bool horizontal_only = true;
  explicit PlateTable3D(const PlateTable& table, int grid = 2049);
  const PlateTable& table() const { return table_; }

  template <class T>
  GRFT_ALWAYS_INLINE Stress3T<T> stress(const T& nx, const T& ny, const T& nz, const T& vx, const T& vy,
                                        const T& vz) const {
    (void)vz;
    using detail::pick;
    using detail::sqrt0;
    using std::abs;
    const T uh2 = vx * vx + vy * vy;
    const T inv_uh = pick<T>(uh2 > 1e-300, T(1.0) / sqrt0(pick<T>(uh2 > 1e-300, uh2, 1.0)), 0.0);
    const T ux = vx * inv_uh, uy = vy * inv_uh;
    // The element acts as a plate of area A m, m = |n_in| = sqrt(a^2 + n_z^2), at the angle with
    // s = sin alpha = a/m, c = cos alpha = -n_z/m. The diamond angle needs no m:
    // q = s/(s + |c|) = a/(a + |n_z|); and m k(alpha) = (a + |n_z|) k(alpha)/(s + |c|), so the
    // grid holds k/(s + |c|) and no square root is taken.
    const Pair<T> k = in_plane(T(nx * ux + ny * uy), nz);
    return {k.f * ux, k.f * uy, k.z};
  }

  /// The stress for the unit velocity (1, 0, 0), (a, b, n_z) the element's normal, times
  /// scale: the law in the motion frame of a horizontally translating body (x along the motion,
  /// z up; every law here is invariant under rotations about z). The evaluator passes its 0/1
  /// mask as the scale, folded into the law's last product. No lateral part: k_y = 0.
  static constexpr bool lateral = false;
  GRFT_ALWAYS_INLINE Stress3 along_x(double a, double b, double nz, double scale = 1.0) const {
    (void)b;
    const Pair<double> k = in_plane(a, nz, scale);
    return {k.f, 0.0, k.z};
  }

  template <class T>
  struct Pair {
    T f, z;
  };
  /// The stress per depth in the plane of motion, (k_fwd, k_z) with k = k_fwd u + k_z z, of an
  /// element with a = n . u and n_z, times scale: the whole law but the direction u (along_x).
  /// Arguments by value: see the evaluator's simd loops.
  template <class T>
  GRFT_ALWAYS_INLINE Pair<T> in_plane(T a, T nz, double scale = 1.0) const {
    using detail::pick;
    using std::abs;
    const T ap = pick<T>(a > 0.0, a, 0.0), den = ap + abs(nz);
    const T q = pick<T>(den > 0.0, ap / pick<T>(den > 0.0, den, 1.0), 0.0);
    const T p = pick<T>(nz <= 0.0, q, T(2.0 - q));
    const Pair<T> k = at_diamond(p);
    const T m = scale * den;
    return {m * k.f, m * k.z};
  }

  /// (k_fwd, k_z) / (sin alpha + |cos alpha|) at diamond angle p: linear in the resampled grid
  /// for double; for an autodiff scalar (src/body/gradient3d.cpp) the exact Steffen interpolant and
  /// its derivative.
  GRFT_ALWAYS_INLINE Pair<double> at_diamond(double p) const {
    // The index's width follows the vector unit (detail::LookupIndex).
    const detail::Interval v = detail::interval(p * scale_, last_);
    return {kf_[v.i] + v.f * dkf_[v.i], kz_[v.i] + v.f * dkz_[v.i]};
  }
  template <class T>
  Pair<T> at_diamond(const T& p) const;

  /// The exact law (Steffen interpolation, trigonometry) for tests and references.
  std::array<double, 3> stress_exact(const double* n, const double* v) const;

 private:
  PlateTable table_;
  // Node values and the differences to the next node (one index, no "i + 1" per gather).
  std::vector<double> kf_, kz_, dkf_, dkz_;
  double scale_;
  std::int64_t last_;
};

/// The speed fractions of Treers, Cao & Stuart (RA-L 2021), shared by the laws that use their
/// decomposition (Li3D, Generic3D): f1(x) = c1 (tanh(c2 x - c3) + tanh c3) / c4 and
/// f23(x) = c1 (atanh(c2 x - c3) + atanh c3) / c4 (constants from the authors' code; both are 0
/// at x = 0 and 1 at x = 1), tabulated at grid - 1 intervals per unit: f1 odd on [-1, 1], f23 on
/// [0, 1], and both at the diamond angle q = e_y / (|e_x| + |e_y|) of a unit horizontal e2 (the
/// motion frame's lookups, along_x).
class TreersFractions {
 public:
  explicit TreersFractions(int grid = 1025);
  static double f1_exact(double x);
  static double f23_exact(double x);
  static double f1_slope(double x);   ///< f1'(x)
  static double f23_slope(double x);  ///< f23'(x)

  /// sgn(s) f1(|s|) (odd, C1 through s = 0) and f23(x), x in [0, 1]: linear in the tabulation
  /// for double; exact, with derivative, for an autodiff scalar (src/body/gradient3d.cpp).
  /// Each from one gather of a float pair (the node and the next, Ends), not two doubles.
  GRFT_ALWAYS_INLINE double f1_odd(double s) const {
    return lookup(p1_.data(), (std::min(std::max(s, -1.0), 1.0) + 1.0) * grid_last_, last1_);
  }
  GRFT_ALWAYS_INLINE double f23_at(double x) const {
    return lookup(p23_.data(), std::min(std::max(x, 0.0), 1.0) * grid_last_, last23_);
  }
  template <class T>
  T f1_odd(const T& s) const;
  template <class T>
  T f23_at(const T& x) const;

  /// f1(e2_y) and f23(|e2_x|) for the unit horizontal e2 along (n_x, n_y), n_h = |(n_x, n_y)| >
  /// 1e-12 (use_n; else e2 = x: f1 = 0, f23 = 1), from one index in the diamond angle of e2:
  /// no square root on the lookups' path (the kernel waits for these gathers; measured about 9%
  /// faster than looking up e2's components).
  struct Horizontal {
    double f1, f23;
  };
  GRFT_ALWAYS_INLINE Horizontal horizontal(double nx, double ny, bool use_n) const {
    const double den = std::abs(nx) + std::abs(ny);
    return at_diamond(use_n ? ny / (use_n ? den : 1.0) : 0.0);
  }
  /// The same at the diamond angle q = e2_y / (|e2_x| + |e2_y|) in [-1, 1].
  GRFT_ALWAYS_INLINE Horizontal at_diamond(double q) const {
    const detail::Interval v = detail::interval((q + 1.0) * grid_last_, last1_);  // t >= 0 (or just below)
    const Ends a = ends(pq1_[v.i]), b = ends(pq23_[v.i]);
    return {a.lo + v.f * (a.hi - a.lo), b.lo + v.f * (b.hi - b.lo)};
  }

  /// A node's value and the next node's, as two floats in one 64-bit word: one gather gives
  /// both ends of the interval (a gather costs per element loaded, so this halves the
  /// lookups' cost; float's 6e-8 relative rounding is far below any table's error here).
  struct Ends {
    double lo, hi;
  };
  GRFT_ALWAYS_INLINE static Ends ends(std::uint64_t w) {
    return {__builtin_bit_cast(float, static_cast<std::uint32_t>(w)),
            __builtin_bit_cast(float, static_cast<std::uint32_t>(w >> 32))};
  }
  static std::uint64_t pack_ends(double lo, double hi);

 private:
  // Linear between the node pair w[i] at t = x / (node spacing), t >= 0 or just below (grid
  // units from the first node).
  GRFT_ALWAYS_INLINE static double lookup(const std::uint64_t* w, double t, std::int64_t last) {
    const detail::Interval v = detail::interval(t, last);
    const Ends e = ends(w[v.i]);
    return e.lo + v.f * (e.hi - e.lo);
  }
  // f1's odd extension on [-1, 1] (2 grid - 1 nodes, one at 0) and f23 on [0, 1] (grid nodes),
  // both at spacing 1 / (grid - 1), each node with the next as pack_ends.
  std::vector<std::uint64_t> p1_, p23_;
  // f1(e2_y) and f23(|e2_x|) at the diamond angle q in [-1, 1] of a unit horizontal e2, 2 grid -
  // 1 nodes, each as pack_ends(node, next node).
  std::vector<std::uint64_t> pq1_, pq23_;
  double grid_last_;                     ///< grid - 1: intervals per unit of x
  std::int64_t last1_ = 0, last23_ = 0;  ///< the last interval of each table: 2 grid - 3, grid - 2
};

namespace detail {
/// The frame of Treers' decomposition for an element with unit normal n and unit velocity v
/// (world frame, z up): e2 = unit horizontal part of n (of v if n is vertical, x if both are),
/// e1 = e2 x z; v = v1 e1 + v23 with v23 in the plane (e2, z); beta = atan2(n_z, n . e2) + pi/2,
/// gamma = -atan2(v23_z, v23 . e2), given by their cosines and sines (cb, sb) and (cg, sg), the
/// latter folded by the mirror x -> -x into cos gamma >= 0: sx = -1 where it was folded (then
/// beta -> -beta and alpha_x -> -alpha_x).
template <class T>
struct TreersFrame {
  T e2x, e2y, e1x, e1y, s1, v23, cb, sb, cg, sg;
  double sx;
};
template <class T>
GRFT_ALWAYS_INLINE TreersFrame<T> treers_frame(const T& nx, const T& ny, const T& nz, const T& vx, const T& vy,
                                               const T& vz) {
  TreersFrame<T> f;
  const T nh = sqrt0(T(nx * nx + ny * ny)), vh = sqrt0(T(vx * vx + vy * vy));
  const bool use_n = nh > 1e-12, use_v = vh > 1e-12;
  const T inh = T(1.0) / pick<T>(use_n, nh, 1.0), ivh = T(1.0) / pick<T>(use_v, vh, 1.0);
  f.e2x = pick<T>(use_n, nx * inh, pick<T>(use_v, vx * ivh, 1.0));
  f.e2y = pick<T>(use_n, ny * inh, pick<T>(use_v, vy * ivh, 0.0));
  f.e1x = f.e2y;
  f.e1y = -f.e2x;  // e2 x z
  f.s1 = vx * f.e1x + vy * f.e1y;
  const T v2 = vx * f.e2x + vy * f.e2y, v3 = vz;
  f.v23 = sqrt0(T(v2 * v2 + v3 * v3));
  // n is a unit vector and n . e1 = 0 (or |n_h| <= 1e-12), so (n . e2, n_z) is already unit:
  // cos beta = -n_z, sin beta = n . e2 with no normalisation.
  f.cb = -nz;
  f.sb = nx * f.e2x + ny * f.e2y;
  const T iv = pick<T>(f.v23 > 1e-300, T(1.0) / pick<T>(f.v23 > 1e-300, f.v23, 1.0), 0.0);
  f.cg = pick<T>(f.v23 > 1e-300, v2 * iv, 1.0);
  f.sg = -v3 * iv;
  f.sx = f.cg < 0.0 ? -1.0 : 1.0;
  f.cg *= f.sx;
  return f;
}
}  // namespace detail

/// Li, Zhang & Goldman 2013 in 3D by the decomposition of Treers, Cao & Stuart (RA-L 2021),
/// in the frame of detail::treers_frame:
///   k = zeta [ -f1(|v1|) alpha_y sgn(v . e1) e1 - f23(|v23|) alpha_x e2 + f23(|v23|) alpha_z z ]
/// with Li's alpha_x, alpha_z at (beta, gamma), alpha_y = alpha_x(0, 0) (the simplest form in
/// Treers' code), and the speed fractions of TreersFractions. Sines and cosines of beta and
/// gamma come from vector components; 2 beta terms from double-angle identities. The law's
/// tension rule (Li2013::tension(), clipped by default) applies to k: clip().
class Li3D {
 public:
  static constexpr bool inclusive = false;
  static constexpr bool horizontal_only = false;
  explicit Li3D(const Li2013& law = Li2013(), int grid = 1025);
  const Li2013& law() const { return law_; }
  static double f1_exact(double x) { return TreersFractions::f1_exact(x); }
  static double f23_exact(double x) { return TreersFractions::f23_exact(x); }

  template <class T>
  GRFT_ALWAYS_INLINE Stress3T<T> stress(const T& nx, const T& ny, const T& nz, const T& vx, const T& vy,
                                        const T& vz) const {
    const detail::TreersFrame<T> f = detail::treers_frame(nx, ny, nz, vx, vy, vz);
    const T c2b = f.cb * f.cb - f.sb * f.sb;
    const T s2b = f.sx * (2.0 * f.sb * f.cb);
    const T &cg = f.cg, &sg = f.sg;
    const Li2013Coefficients& C = law_.coefficients();
    const T az = C.A00 + C.A10 * c2b + C.B11 * (s2b * cg + c2b * sg) + C.B01 * sg + C.Bm11 * (sg * c2b - cg * s2b);
    const T ax = f.sx * (C.C11 * (c2b * cg - s2b * sg) + C.C01 * cg + C.Cm11 * (cg * c2b + sg * s2b) + C.D10 * s2b);
    const T f23 = fr_.f23_at(f.v23);
    const T side = -alpha_y_ * fr_.f1_odd(f.s1);
    const double z = law_.zeta();
    return clip({z * (side * f.e1x - f23 * ax * f.e2x), z * (side * f.e1y - f23 * ax * f.e2y), z * f23 * az}, nx, ny,
                nz);
  }

  /// The tension rule (TensionRule, li2013.hpp): k - max(k . n, 0) n when clipped. n is the
  /// element's outward unit normal in the frame of k.
  template <class T>
  GRFT_ALWAYS_INLINE Stress3T<T> clip(const Stress3T<T>& k, const T& nx, const T& ny, const T& nz) const {
    using detail::pick;
    // The rule as a 0/1 factor, not a bool: "bool && bool" here made GCC give up vectorising
    // the evaluator's loops (Li's motion-frame kernel ran at 6 ns per element instead of 1.6).
    const T kn = k.x * nx + k.y * ny + k.z * nz;
    const T c = pick<T>(kn > 0.0, T(clip_ * kn), 0.0);
    return {k.x - c * nx, k.y - c * ny, k.z - c * nz};
  }

  /// The stress for the unit velocity (1, 0, 0), times scale (the motion frame: see
  /// PlateTable3D::along_x). stress() with v = x: v1 = e2_y, v2 = e2_x, v3 = 0, so gamma = 0
  /// (cos gamma = 1 after the fold, sin gamma = 0) and Li's series keeps five of its ten terms.
  /// The speed fractions come from tables in the diamond angle of e2 (within the same
  /// resampling error of the exact ones as stress()'s tables; tests/media/test_medium3d.cpp).
  static constexpr bool lateral = true;
  GRFT_ALWAYS_INLINE Stress3 along_x(double nx, double ny, double nz, double scale = 1.0) const {
    const double nh2 = nx * nx + ny * ny, nh = std::sqrt(nh2);
    const bool use_n = nh2 > 1e-24;  // |n_h| > 1e-12
    // 1/|n_h| = |n_h| / |n_h|^2: the square root and the division run side by side (the
    // lookups below wait for this value; 1/sqrt would chain them).
    const double inh = nh * (1.0 / (use_n ? nh2 : 1.0));
    const double e2x = use_n ? nx * inh : 1.0, e2y = use_n ? ny * inh : 0.0;  // e1 = (e2y, -e2x)
    // cos beta = -n_z, sin beta = n . e2 = |n_h| (stress() forms n . e2, which differs from it
    // by rounding, or by at most 1e-12 for a vertical normal).
    const double cb = -nz, sb = nh;
    const double c2b = cb * cb - nh2;
    const double sx = e2x < 0.0 ? -1.0 : 1.0;  // the fold of gamma: cos gamma = v2 / |v2|
    const double s2b = sx * (2.0 * sb * cb);
    const Li2013Coefficients& C = law_.coefficients();
    const double az = C.A00 + C.A10 * c2b + (C.B11 - C.Bm11) * s2b;
    const double ax = sx * (C.C01 + (C.C11 + C.Cm11) * c2b + C.D10 * s2b);
    const TreersFractions::Horizontal h = fr_.horizontal(nx, ny, use_n);
    const double fax = h.f23 * ax;
    const double side = -alpha_y_ * h.f1;
    const double z = scale * law_.zeta();
    return clip(Stress3{z * (side * e2y - fax * e2x), z * (-side * e2x - fax * e2y), z * h.f23 * az}, nx, ny, nz);
  }

 private:
  Li2013 law_;
  double alpha_y_;
  TreersFractions fr_;
  double clip_;  ///< 1 if law_.tension() == TensionRule::clipped, else 0
};

/// A generic table (GenericTable: the DEM's `grft dem generic-sweep`, or any measured
/// alpha_x, alpha_z(beta, gamma)) in 3D by the same decomposition as Li3D:
///   k = -f1(|v1|) alpha_y sgn(v . e1) e1 - f23(|v23|) alpha_x e2 + f23(|v23|) alpha_z z,
/// alpha_x, alpha_z the table's at (beta, gamma) and alpha_y = the table's alpha_x(0, 0) (as
/// Li3D takes Li's). With the table made from Li's formula it is Li3D, to the interpolation
/// error (tests/media/test_medium3d.cpp).
/// Lookup without trigonometry: beta is folded into [-pi/2, pi/2] by its 180-degree period
/// (cos beta >= 0) and the mirror (beta -> -beta where gamma was folded), and both angles are
/// taken as diamond angles p = s / (|s| + c) in [-1, 1] (c >= 0), monotone in the angle; the
/// table's interpolant is resampled onto `cells` x `cells` uniform cells in (p_beta, p_gamma),
/// each holding the bilinear form of alpha_x and alpha_z (8 doubles, one 64-byte line), and
/// read bilinearly. The motion frame (gamma = 0) reads the row p_gamma = 0 only, linearly, from
/// arrays of its own, in float pairs (TreersFractions::Ends).
/// Stated resampling error: kResampleBound (tests/media/test_medium3d.cpp checks it on the shipped
/// table and on Li's).
class Generic3D {
 public:
  static constexpr bool inclusive = false;
  static constexpr bool horizontal_only = false;
  static constexpr bool lateral = true;
  /// `cells` per angle (even, at least 8); `fraction_grid` as TreersFractions.
  explicit Generic3D(const GenericTable& table, int cells = 96, int fraction_grid = 1025);
  const GenericTable& table() const { return table_; }
  int cells() const { return static_cast<int>(cells_); }
  /// The resampled grid's largest departure from the table's interpolant at the default
  /// cells, as a fraction of the table's largest |alpha|: measured 4.6e-4 on Li's form
  /// tabulated every 15 degrees and 1.2e-3 on the shipped DEM table, whose measured values bend
  /// more sharply (20,000 random points; tests/media/test_medium3d.cpp; 2.0e-3 before the cells
  /// on the crease were split into triangles). That is some 40 times below the DEM table's own
  /// statistical error (about 5% of its zeta).
  static constexpr double kResampleBound = 2.5e-3;

  template <class T>
  GRFT_ALWAYS_INLINE Stress3T<T> stress(const T& nx, const T& ny, const T& nz, const T& vx, const T& vy,
                                        const T& vz) const {
    using std::abs;
    const detail::TreersFrame<T> f = detail::treers_frame(nx, ny, nz, vx, vy, vz);
    // beta into [-pi/2, pi/2] (period pi: (cos, sin) -> -(cos, sin) where cos < 0), mirrored
    // where gamma was folded. A vertical face (|n_z| <= kVerticalTolerance) counts as n_z = +0:
    // the table's beta = +90 and -90 deg rows differ by its noise, and the sign of a rounding
    // residue must not pick between them.
    const double t = f.cb < -kVerticalTolerance ? -1.0 : 1.0;
    const T cbf = t * f.cb, sbf = (t * f.sx) * f.sb;
    const T pb = sbf / T(abs(sbf) + cbf), pg = f.sg / T(abs(f.sg) + f.cg);  // denominators >= 1
    const Pair<T> a = at_diamond(pb, pg);
    const T ax = f.sx * a.x;
    const T f23 = fr_.f23_at(f.v23);
    const T side = -alpha_y_ * fr_.f1_odd(f.s1);
    return {side * f.e1x - f23 * ax * f.e2x, side * f.e1y - f23 * ax * f.e2y, f23 * a.z};
  }

  /// The stress for the unit velocity (1, 0, 0), times scale (the motion frame: see
  /// PlateTable3D::along_x): gamma = 0, so the row p_gamma = 0 of the grid.
  GRFT_ALWAYS_INLINE Stress3 along_x(double nx, double ny, double nz, double scale = 1.0) const {
    const double nh2 = nx * nx + ny * ny, nh = std::sqrt(nh2);
    const bool use_n = nh2 > 1e-24;  // |n_h| > 1e-12
    // Three quotients from one division (the kernel's divisions cost as much as its lookups):
    // 1 / |n_h|^2, 1 / (|n_x| + |n_y|) (the diamond angle of e2) and 1 / (|n_h| + |n_z|) (that
    // of beta; >= 1 for a unit normal).
    const double anz = std::abs(nz), a = use_n ? nh2 : 1.0, b = use_n ? std::abs(nx) + std::abs(ny) : 1.0;
    const double c = nh + anz, r = 1.0 / (a * b * c);
    const double inh = nh * (r * (b * c));
    const double e2x = use_n ? nx * inh : 1.0, e2y = use_n ? ny * inh : 0.0;  // e1 = (e2y, -e2x)
    // cos beta = -n_z, sin beta = |n_h|; folded (as in stress()): sin -> t sx |n_h|, cos -> |n_z|.
    const double sx = e2x < 0.0 ? -1.0 : 1.0;
    const double sbf = (nz > kVerticalTolerance ? -sx : sx) * nh;  // vertical counts as +0 (stress())
    const double pb = sbf * (r * (a * b));
    const detail::Interval vb = detail::interval((pb + 1.0) * half_, last_);
    const detail::LookupIndex ib = vb.i;
    const double fb = vb.f;
    const TreersFractions::Ends x = TreersFractions::ends(r_x_[ib]), z = TreersFractions::ends(r_z_[ib]);
    const double ax = sx * (x.lo + fb * (x.hi - x.lo)), az = z.lo + fb * (z.hi - z.lo);
    const TreersFractions::Horizontal h = fr_.at_diamond(use_n ? ny * (r * (a * c)) : 0.0);
    const double fax = h.f23 * ax;
    const double side = -alpha_y_ * h.f1;
    return {scale * (side * e2y - fax * e2x), scale * (-side * e2x - fax * e2y), scale * (h.f23 * az)};
  }

  template <class T>
  struct Pair {
    T x, z;
  };
  /// (alpha_x, alpha_z) at diamond angles (p_beta, p_gamma), beta and gamma in the domain:
  /// bilinear in the resampled grid for double; for an autodiff scalar (src/body/gradient3d.cpp) the
  /// table's own interpolant with its derivatives.
  GRFT_ALWAYS_INLINE Pair<double> at_diamond(double pb, double pg) const {
    const Cell k = cell(pb, pg);
    const std::uint64_t* q = cell_.data();
    using E = TreersFractions::Ends;
    const E x0 = TreersFractions::ends(q[k.c]), x1 = TreersFractions::ends(q[k.c + 1]);
    const E z0 = TreersFractions::ends(q[k.c + 2]), z1 = TreersFractions::ends(q[k.c + 3]);
    return {x0.lo + k.fb * x0.hi + k.fg * x1.lo + k.w * x1.hi, z0.lo + k.fb * z0.hi + k.fg * z1.lo + k.w * z1.hi};
  }
  /// The grid cell at diamond angles (p_beta, p_gamma): its first word's index c, the fractions
  /// (fb, fg) into it, and the twist term w with its slopes (wb, wg) in fb and fg (the dual form
  /// reads them). The twist term is bilinear (fb fg), except in the cells the crease gamma = -beta
  /// crosses (p_gamma = -p_beta: their anti-diagonal) under the crease interpolant, which are two
  /// linear triangles meeting along it (max(0, fb + fg - 1)), so that the kink stays one.
  struct Cell {
    detail::LookupIndex c;
    double fb, fg, w, wb, wg;
  };
  GRFT_ALWAYS_INLINE Cell cell(double pb, double pg) const {
    const detail::Interval b = detail::interval((pb + 1.0) * half_, last_);
    const detail::Interval g = detail::interval((pg + 1.0) * half_, last_);
    using I = detail::LookupIndex;
    const bool tri = b.i + g.i == static_cast<I>(crease_diagonal_);
    const double up = b.f + g.f - 1.0 > 0.0 ? 1.0 : 0.0;
    return {4 * (g.i * static_cast<I>(cells_) + b.i), b.f, g.f, tri ? std::max(0.0, b.f + g.f - 1.0) : b.f * g.f,
            tri ? up : g.f, tri ? up : b.f};
  }
  template <class T>
  Pair<T> at_diamond(const T& pb, const T& pg) const;

  /// The angle of a diamond angle p in [-1, 1]: atan2(p, 1 - |p|).
  static double angle_of(double p) { return std::atan2(p, 1.0 - std::abs(p)); }

 private:
  GenericTable table_;
  TreersFractions fr_;
  double alpha_y_;
  std::int64_t cells_, last_;
  double half_;  ///< cells / 2: grid units per unit of p
  /// ib + ig of the cells that are two triangles: last_ (the anti-diagonal) when the table's
  /// interpolant is crease, else -1 (none). An index, not a bool: a bool member read in the
  /// evaluator's loops makes GCC pick byte-wide vectors and give the loop up (issue 36).
  std::int64_t crease_diagonal_;
  // Cell (ib, ig) at 4 (ig cells + ib): alpha_x's (a00, a10 - a00) and (a01 - a00, a11 - a10 -
  // a01 + a00), then alpha_z's, each pair as two floats (TreersFractions::pack_ends): four
  // gathers per lookup, not eight (float's 6e-8 relative rounding is far below
  // kResampleBound).
  std::vector<std::uint64_t> cell_;
  // The row p_gamma = 0 (the motion frame's): alpha_x and alpha_z at each node p_beta and the
  // next, TreersFractions::pack_ends (one gather each; GCC does not gather from an offset
  // into the interleaved cells).
  std::vector<std::uint64_t> r_x_, r_z_;
};

/// The 3D-RFT fitting coefficients c_ik (rows f1, f2, f3; 20 basis terms), full precision, from
/// the coefficient file of the authors' public code (data/coefficients/rft3d_agarwal2023.csv
/// holds the same numbers; a test compares them). Compile-time constants, so the hot loop
/// folds them into its instructions.
inline constexpr double kRft3dCoefficients[3][20] = {
    {0.002123192306939401, -0.023201508956760618, -0.20890444686569043, -0.43083019548424073, -0.0025905720897216183,
     0.48871996725035843,  -0.004153765501704979, 0.07204047477136431,  -0.02750272692397948, -0.08772479978683757,
     0.01991927818687973,  -0.4596064048809315,   0.4079942054044816,   -0.10107457848281104, -0.06576095583505773,
     0.05664371908983151,  -0.09269480045038304,  0.018916364116861817, 0.010333887597873669, 0.15119857390749405},
    {-0.0679594064623221,   -0.10941093979819795, 0.04724848345105701,  -0.06913545257893848, -0.05834511075478552,
     -0.6587987548484134,   -0.11984566565210929, -0.25738559813516015, -0.268340015606591,   0.026915095620397518,
     -0.007361194757089565, 0.637579095574244,    0.08996495944668581,  0.2106858902191945,   0.04747649858624,
     0.20406197478168972,   0.18519256440350132,  0.049343624663323156, 0.13526922711021896,  -0.3320721573094096},
    {-0.026339162339746803, -0.03436340480204988, 0.4525585746353644,     0.008348121200407784, 0.025525966952465715,
     -1.3128956227904747,   -0.05531653282724804, 0.06790444851972222,    -0.16403935160359076, 0.022868662385390336,
     0.029265972605470886,  0.9540635879661364,   -0.0013060591344465824, -0.11027977658464083, 0.01486657913188451,
     -0.027300984541336525, 0.10910885369039325,  -0.04097218375952962,   0.07880471469154703,  -0.2751911912067915},
};

/// Medium parameters of the 3D-RFT (Agarwal et al. 2023).
struct Rft3DParameters {
  double bulk_density = 1530.0;  ///< rho_c (kg/m^3); default the paper's effective density
  double mu_internal = 0.36;     ///< internal friction (tan 20 deg, glass beads, paper fn. 3)
  double mu_surface = 0.27;      ///< intruder-medium friction (the paper's mu_pi)
  double gravity = 9.81;         ///< g (m/s^2)
};

/// Agarwal, Goldman & Kamrin, PNAS 2023 (3D-RFT). Local frame: r = unit horizontal part of v
/// (of n if v is vertical, x if both are), theta = z x r. Angles, from vector components:
///   cos beta = |n_z|, sin beta = s |n_h| with s = -1 if (n.r >= 0) == (n_z >= 0) else +1
///   (the published quadrant rule), cos gamma = |v_h|, sin gamma = -v_z,
///   psi = atan(n.theta / n.r) in [-pi/2, pi/2] (the published implementation's branch), so
///   cos psi = |n.r| / |n_h|, sin psi = sgn(n.r) n.theta / |n_h|.
/// Then sin beta (cos psi, sin psi) = -sgn(n_z) (n.r, n.theta): the sign of n.r cancels, and
/// the law is continuous across n.r = 0 (a full-circle psi, atan2, would flip the horizontal
/// term there: issue 17). What is left is the published fit's own jump across n_z = 0
/// (beta = +pi/2 against -pi/2). Tie-break there (a sphere's equator, a box's sides):
/// |n_z| <= 1e-12 counts as n_z = +0, so rounding noise cannot flip the element's force.
/// alpha_gen from the 20-term basis; the surface friction cap limits the tangential part to
/// mu_surface times the normal part; the stress is xi_n alpha, xi_n = rho_c g (894 mu^3 -
/// 386 mu^2 + 89 mu) with mu the internal friction. Leading elements: n . v >= 0 (the paper's
/// rule, inclusive: faces parallel to the motion count).
class Rft3D {
 public:
  static constexpr bool inclusive = true;
  static constexpr bool horizontal_only = false;
  using Parameters = Rft3DParameters;
  explicit Rft3D(const Parameters& p = Parameters());
  const Parameters& parameters() const { return p_; }
  double xi_n() const { return xi_n_; }
  /// The published coefficients c_ik, i = f1..f3, k = 1..20 (full precision).
  static const double (&coefficients())[3][20];
  /// alpha_gen (before cap and xi_n) in the (r, theta, z) frame at angles (beta, gamma, psi):
  /// the published definition with trigonometry, for tests.
  static std::array<double, 3> generic(double beta, double gamma, double psi);

  template <class T>
  GRFT_ALWAYS_INLINE Stress3T<T> stress(const T& nx, const T& ny, const T& nz, const T& vx, const T& vy,
                                        const T& vz) const {
    using detail::pick;
    using detail::sqrt0;
    using std::abs;
    // r = v_h / |v_h| and theta = z x r are never formed: with n_h = (n . r) r + (n . theta) theta
    // and sin beta (cos psi, sin psi) = s (n . r, n . theta), s = -sgn(n_z) (class comment),
    //   n . r |v_h| = n_h . v_h,
    //   x3 = cos psi cos gamma sin beta + sin gamma cos beta = s n_h . v_h + sin gamma cos beta,
    //   alpha_h = (f1 sin beta cos psi + f2 cos gamma) r + f1 sin beta sin psi theta
    //           = f1 s n_h + f2 v_h,
    // so neither |n_h| nor a division is needed, and a vertical velocity (the paper's frame then
    // takes r along n_h) needs no case of its own.
    // The stress is k = c_n n + c_v v_h + c_z z with scalars of n_z, nv = n . v_h, |v_h|, v_z.
    const T vh = sqrt0(T(vx * vx + vy * vy)), nv = nx * vx + ny * vy;
    const T nze = pick<T>(abs(nz) <= kVerticalTolerance, 0.0, nz);
    const double s = nze >= 0.0 ? -1.0 : 1.0;
    const T cb = abs(nze), sg = -vz;
    const T x1 = sg, x2 = cb, x3 = s * nv + sg * cb;
    const T f1 = poly20<0>(x1, x2, x3), f2 = poly20<1>(x1, x2, x3), f3 = poly20<2>(x1, x2, x3);
    // alpha = f1 s n_h + f2 v_h + (-f1 cb - f2 sg - f3) z with n_h = n - n_z z.
    const T An = s * f1, Av = f2, Az = -f1 * cb - f2 * sg - f3 - An * nz;
    // friction cap: normal part an = alpha . n; tangential |alpha x n|, from
    // |v_h x n|^2 = |v_h|^2 - nv^2, |z x n|^2 = 1 - n_z^2, (v_h x n).(z x n) = -nv n_z
    // (no difference of two large squares).
    const T an = An + Av * nv + Az * nz;
    const T t2 = Av * Av * (vh * vh - nv * nv) + Az * Az * (1.0 - nz * nz) - 2.0 * (Av * Az) * (nv * nz);
    const T at_norm = sqrt0(pick<T>(t2 > 0.0, t2, 0.0));
    const T lim = p_.mu_surface * abs(an);
    const T cap = pick<T>(at_norm > lim, lim / pick<T>(at_norm > lim, at_norm, 1.0), 1.0);
    // k = xi_n (an n + cap (alpha - an n))
    const T cn = xi_n_ * ((1.0 - cap) * an + cap * An), cv = xi_n_ * (cap * Av), cz = xi_n_ * (cap * Az);
    return {cn * nx + cv * vx, cn * ny + cv * vy, cn * nz + cz};
  }

  /// The stress for the unit velocity (1, 0, 0), times scale (the motion frame: see
  /// PlateTable3D::along_x). stress() with v = x: |v_h| = 1, n . v_h = n_x, sin gamma = 0, so
  /// x1 = 0 and each row of the basis keeps the ten terms without x1.
  static constexpr bool lateral = true;
  GRFT_ALWAYS_INLINE Stress3 along_x(double nx, double ny, double nz, double scale = 1.0) const {
    const double nze = std::abs(nz) <= kVerticalTolerance ? 0.0 : nz;
    const double s = nze >= 0.0 ? -1.0 : 1.0;  // as in stress()
    const double cb = std::abs(nze), x3 = s * nx;
    const double f1 = poly20_x1zero<0>(cb, x3), f2 = poly20_x1zero<1>(cb, x3), f3 = poly20_x1zero<2>(cb, x3);
    const double An = s * f1, Av = f2, Az = -f1 * cb - f3 - An * nz;
    const double an = An + Av * nx + Az * nz;
    const double t2 = Av * Av * (1.0 - nx * nx) + Az * Az * (1.0 - nz * nz) - 2.0 * (Av * Az) * (nx * nz);
    const double at_norm = std::sqrt(t2 > 0.0 ? t2 : 0.0);
    const double lim = p_.mu_surface * std::abs(an);
    const double cap = at_norm > lim ? lim / (at_norm > lim ? at_norm : 1.0) : 1.0;
    const double xs = scale * xi_n_;
    const double cn = xs * ((1.0 - cap) * an + cap * An), cv = xs * (cap * Av), cz = xs * (cap * Az);
    return {cn * nx + cv, cn * ny, cn * nz + cz};
  }

 private:
  // f_i = sum_k c_ik T_k written as short independent sums (long left-to-right sums stall).
  template <int Row, class T>
  GRFT_ALWAYS_INLINE static T poly20(const T& x1, const T& x2, const T& x3) {
    constexpr const double* k = kRft3dCoefficients[Row];
    const T x11 = x1 * x1, x22 = x2 * x2, x33 = x3 * x3;
    const T s0 = k[0] + k[1] * x1 + k[2] * x2 + k[3] * x3 + k[4] * x11;
    const T s1 = k[5] * x22 + k[6] * x33 + k[7] * (x1 * x2) + k[8] * (x2 * x3) + k[9] * (x3 * x1);
    const T s2 =
        k[10] * (x11 * x1) + k[11] * (x22 * x2) + k[12] * (x33 * x3) + k[13] * (x1 * x22) + k[14] * (x2 * x11);
    const T s3 =
        k[15] * (x2 * x33) + k[16] * (x3 * x22) + k[17] * (x3 * x11) + k[18] * (x1 * x33) + k[19] * (x1 * x2 * x3);
    return T((s0 + s1) + (s2 + s3));
  }
  // poly20 at x1 = 0 (the terms with x1 dropped; a product with a literal 0 is not folded
  // away without -ffast-math).
  template <int Row>
  GRFT_ALWAYS_INLINE static double poly20_x1zero(double x2, double x3) {
    constexpr const double* k = kRft3dCoefficients[Row];
    const double x22 = x2 * x2, x33 = x3 * x3;
    const double s0 = k[0] + k[2] * x2 + k[3] * x3 + k[5] * x22 + k[6] * x33;
    const double s1 = k[8] * (x2 * x3) + k[11] * (x22 * x2) + k[12] * (x33 * x3);
    const double s2 = k[15] * (x2 * x33) + k[16] * (x3 * x22);
    return (s0 + s1) + s2;
  }
  Parameters p_;
  double xi_n_;
};

using Medium3D = std::variant<PlateTable3D, Li3D, Rft3D, Generic3D>;

/// The underside weight a law takes when the caller names none (EvalOptions::underside_weight
/// unset): its generic table's default (0.85 for a DEM table's whole plate) under Generic3D, 1
/// (the plain sum) for the others; the 2D rule (default_underside_weight(const Medium2D&)).
inline double default_underside_weight(const Medium3D& m) {
  const auto* g = std::get_if<Generic3D>(&m);
  return g ? g->table().default_underside_weight() : 1.0;
}

/// The leading test of a law, from its rule: n . v > tol (strict) or n . v >= -tol (inclusive),
/// n . v the element normal against the unit local velocity. The one place the rule is written;
/// the evaluator, the quadrature references and the benches call it.
template <class Law>
GRFT_ALWAYS_INLINE bool leads(double n_dot_v) {
  return Law::inclusive ? n_dot_v >= -kLeadTolerance : n_dot_v > kLeadTolerance;
}
/// The leading weight in [0, 1] as c + s (n . v), clamped: the law's rule, or with a ramp of
/// width w > 0 in n . v (EvalOptions::lead_ramp) a linear weight that reaches the rule's full
/// weight at the rule's threshold: strict laws clamp(x / w), inclusive laws clamp(1 + x / w).
/// The ramp is continuous in n and v (the rule jumps at n . v = 0) and differs from the rule
/// only for 0 < x < w (strict: less force) or -w < x < 0 (inclusive: more). Without a ramp, s is
/// so steep that the weight is exactly the rule: 0 or 1 except within 1e-300 of the threshold.
struct LeadWeight {
  double c, s;
  GRFT_ALWAYS_INLINE double operator()(double n_dot_v) const {
    const double x = c + s * n_dot_v;
    return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
  }
};
template <class Law>
inline LeadWeight lead_weight(double ramp) {
  constexpr double kSteep = 1e300;
  if (ramp > 0.0) return {Law::inclusive ? 1.0 : 0.0, 1.0 / ramp};
  return Law::inclusive ? LeadWeight{1.0 + kLeadTolerance * kSteep, kSteep}
                        : LeadWeight{-kLeadTolerance * kSteep, kSteep};
}

inline bool leads(const Medium3D& m, double n_dot_v) {
  return std::visit([n_dot_v](const auto& law) { return leads<std::decay_t<decltype(law)>>(n_dot_v); }, m);
}

}  // namespace grft
