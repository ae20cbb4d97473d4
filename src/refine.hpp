#pragma once
// Private: the successive-refinement rule shared by the 2D and 3D error targets
// (adaptive2d.hpp, adaptive3d.hpp document it for users).
namespace grft::detail {

template <class Value>
struct Refined {
  Value value{};
  int n = 0;               // resolution of `value`
  double estimate = 0;     // safety * d2 / |value|
  bool converged = false;
};

/// Doubles n from `start`: with F_n, F_2n, F_4n and d1 = dist(F_2n, F_n), d2 = dist(F_4n, F_2n),
/// accepts F_4n once safety * d2 / mag(F_4n) <= tol and the changes shrink as a convergent method's
/// do (d2 <= d1 / 2), or have stopped (d2 <= 1e-12 mag: exact bodies); a zero value is exact.
/// Stops with converged = false when 4n would pass max_n.
template <class Value, class Eval, class Dist, class Mag>
Refined<Value> refine(const Eval& at, const Dist& dist, const Mag& mag, int start, int max_n, double tol,
                      double safety) {
  Refined<Value> r;
  int n = start;
  Value w0 = at(n), w1 = at(2 * n);
  while (4 * n <= max_n) {
    Value w2 = at(4 * n);
    const double m = mag(w2), d1 = dist(w1, w0), d2 = dist(w2, w1);
    r.value = w2;
    r.n = 4 * n;
    r.estimate = m > 0.0 ? safety * d2 / m : 0.0;
    if (m == 0.0 || (r.estimate <= tol && (d2 <= 0.5 * d1 || d2 <= 1e-12 * m))) {
      r.converged = true;
      return r;
    }
    w0 = w1;
    w1 = w2;
    n *= 2;
  }
  return r;
}

}  // namespace grft::detail
