#pragma once
/// \file body/dual.hpp (internal)
/// A forward-mode dual number with N fixed tangents, for the evaluator's Jacobian kernel
/// (pose_jacobian.cpp): the laws' stress() templates and the free-surface clip run on it
/// unchanged, so the derivatives are those of the hot path's own arithmetic (its resampled
/// tables included). No allocation, every operation inlined; comparisons read the value.
#include <array>
#include <cmath>

#include "grft/media/medium3d.hpp"  // GRFT_ALWAYS_INLINE, detail::sqrt0

namespace grft::detail {

template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};
  Dual() = default;
  // Implicit from a constant (the laws write T(1.0) and mix constants with T).
  GRFT_ALWAYS_INLINE Dual(double x) : v(x) {}  // NOLINT(google-explicit-constructor)
  static GRFT_ALWAYS_INLINE Dual seed(double x, int slot) {
    Dual r(x);
    r.d[slot] = 1.0;
    return r;
  }
  GRFT_ALWAYS_INLINE Dual& operator+=(const Dual& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) d[i] += b.d[i];
    return *this;
  }
  GRFT_ALWAYS_INLINE Dual& operator-=(const Dual& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) d[i] -= b.d[i];
    return *this;
  }
  GRFT_ALWAYS_INLINE Dual& operator*=(double s) {
    v *= s;
    for (int i = 0; i < N; ++i) d[i] *= s;
    return *this;
  }
};

template <int N>
GRFT_ALWAYS_INLINE double value_of(const Dual<N>& a) {
  return a.v;
}

template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r;
  r.v = -a.v;
  for (int i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  return a += b;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  return a -= b;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator+(Dual<N> a, double b) {
  a.v += b;
  return a;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator+(double b, Dual<N> a) {
  a.v += b;
  return a;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator-(Dual<N> a, double b) {
  a.v -= b;
  return a;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator-(double b, const Dual<N>& a) {
  Dual<N> r = -a;
  r.v += b;
  return r;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v * b.v;
  for (int i = 0; i < N; ++i) r.d[i] = a.v * b.d[i] + b.v * a.d[i];
  return r;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator*(Dual<N> a, double s) {
  return a *= s;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator*(double s, Dual<N> a) {
  return a *= s;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double ib = 1.0 / b.v, q = a.v * ib;
  Dual<N> r;
  r.v = q;
  for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - q * b.d[i]) * ib;
  return r;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator/(Dual<N> a, double s) {
  return a *= 1.0 / s;
}
template <int N>
GRFT_ALWAYS_INLINE Dual<N> operator/(double s, const Dual<N>& b) {
  const double ib = 1.0 / b.v, q = s * ib;
  Dual<N> r;
  r.v = q;
  for (int i = 0; i < N; ++i) r.d[i] = -q * ib * b.d[i];
  return r;
}
// Comparisons read the value (the laws branch on values, never on derivatives).
template <int N>
GRFT_ALWAYS_INLINE bool operator<(const Dual<N>& a, const Dual<N>& b) {
  return a.v < b.v;
}
template <int N>
GRFT_ALWAYS_INLINE bool operator>(const Dual<N>& a, const Dual<N>& b) {
  return a.v > b.v;
}
template <int N>
GRFT_ALWAYS_INLINE bool operator<(const Dual<N>& a, double b) {
  return a.v < b;
}
template <int N>
GRFT_ALWAYS_INLINE bool operator>(const Dual<N>& a, double b) {
  return a.v > b;
}
template <int N>
GRFT_ALWAYS_INLINE bool operator<=(const Dual<N>& a, double b) {
  return a.v <= b;
}
template <int N>
GRFT_ALWAYS_INLINE bool operator>=(const Dual<N>& a, double b) {
  return a.v >= b;
}
/// |a| with derivative sgn(a) a' (0 at a = 0, the one-sided convention of gradient3d.hpp).
template <int N>
GRFT_ALWAYS_INLINE Dual<N> abs(const Dual<N>& a) {
  return a.v > 0.0 ? a : (a.v < 0.0 ? -a : Dual<N>(0.0));
}
/// sqrt with derivative a' / (2 sqrt a), and 0 at a = 0 (sqrt0's convention).
template <int N>
GRFT_ALWAYS_INLINE Dual<N> sqrt_dual(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  Dual<N> r(s);
  if (s > 0.0) {
    const double k = 0.5 / s;
    for (int i = 0; i < N; ++i) r.d[i] = k * a.d[i];
  }
  return r;
}

}  // namespace grft::detail
