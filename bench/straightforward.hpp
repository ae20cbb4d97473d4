#pragma once
// Straightforward versions of the three 3D laws, as a baseline for bench/evaluator_bench.cpp:
// array of structs, angles by atan2/acos, stresses by sin/cos of those angles, f1/f23 by
// tanh/atanh, per element. Same physics as grft's kernels (the benchmark checks agreement).
#include <array>
#include <cmath>
#include <vector>

#include <grft/grft.hpp>

namespace bench {

struct Element {
  double c[3], n[3], area;
};

inline std::vector<Element> elements_of(const grft::Surface& s) {
  std::vector<Element> e(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    e[i] = {{s.cx()[i], s.cy()[i], s.cz()[i]}, {s.nx()[i], s.ny()[i], s.nz()[i]}, s.area()[i]};
  return e;
}

// Translation only, identity rotation, body origin at p; each element's force at its centroid
// (depth * A). Torque = true also sums the torque about the body origin (grft's default moment
// point) from the centroid levers: grft's outputs (grft also clips the elements cut by the
// surface exactly and takes the exact lever of the depth-weighted load). Returns {F, M}.
template <bool Torque, class Stress>
std::array<Eigen::Vector3d, 2> sum(const std::vector<Element>& els, const double p[3], const double v[3],
                                   Stress&& stress) {
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  const double vn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double vh[3] = {v[0] / vn, v[1] / vn, v[2] / vn};
  for (const auto& e : els) {
    const double depth = -(e.c[2] + p[2]);
    if (depth <= 0) continue;
    const double ndv = e.n[0] * vh[0] + e.n[1] * vh[1] + e.n[2] * vh[2];
    if (ndv <= 0) continue;
    double k[3];
    stress(e.n, vh, k);
    const double w = depth * e.area, f[3] = {k[0] * w, k[1] * w, k[2] * w};
    for (int c = 0; c < 3; ++c) F[c] += f[c];
    if (Torque) {
      M[0] += e.c[1] * f[2] - e.c[2] * f[1];
      M[1] += e.c[2] * f[0] - e.c[0] * f[2];
      M[2] += e.c[0] * f[1] - e.c[1] * f[0];
    }
  }
  return {Eigen::Vector3d(F[0], F[1], F[2]), Eigen::Vector3d(M[0], M[1], M[2])};
}
template <class Stress>
Eigen::Vector3d drag(const std::vector<Element>& els, const double p[3], const double v[3], Stress&& stress) {
  return sum<false>(els, p, v, stress)[0];
}
template <class Stress>
std::array<Eigen::Vector3d, 2> wrench(const std::vector<Element>& els, const double p[3], const double v[3],
                                      Stress&& stress) {
  return sum<true>(els, p, v, stress);
}

struct TableNaive {
  const grft::PlateTable* t;
  void operator()(const double* n, const double* v, double* k) const {
    const double uh = std::hypot(v[0], v[1]), ux = v[0] / uh, uy = v[1] / uh;
    const double a = n[0] * ux + n[1] * uy, m = std::hypot(a, n[2]);
    const double alpha = std::atan2(a, -n[2]);
    const auto kk = t->horizontal_per_depth(alpha);
    k[0] = m * kk[0] * ux;
    k[1] = m * kk[0] * uy;
    k[2] = m * kk[1];
  }
};

struct LiNaive {
  grft::Li2013 li = grft::Li2013();
  double ay = li.generic(0, 0)[0];
  void operator()(const double* n, const double* v, double* k) const {
    const double nh = std::hypot(n[0], n[1]);
    double e2[2] = {n[0] / nh, n[1] / nh};
    if (nh < 1e-12) {
      const double vh = std::hypot(v[0], v[1]);
      e2[0] = vh > 1e-12 ? v[0] / vh : 1.0;
      e2[1] = vh > 1e-12 ? v[1] / vh : 0.0;
    }
    const double e1[2] = {e2[1], -e2[0]};
    const double s1 = v[0] * e1[0] + v[1] * e1[1];
    const double v2 = v[0] * e2[0] + v[1] * e2[1], v3 = v[2];
    const double beta = std::atan2(n[2], n[0] * e2[0] + n[1] * e2[1]) + grft::kPi / 2;
    const double gamma = -std::atan2(v3, v2);
    const auto a = li.generic(beta, gamma);
    const double f1 = grft::Li3D::f1_exact(std::abs(s1)), f23 = grft::Li3D::f23_exact(std::hypot(v2, v3));
    const double side = -f1 * ay * (s1 > 0 ? 1.0 : (s1 < 0 ? -1.0 : 0.0));
    k[0] = li.zeta() * (side * e1[0] - f23 * a[0] * e2[0]);
    k[1] = li.zeta() * (side * e1[1] - f23 * a[0] * e2[1]);
    k[2] = li.zeta() * f23 * a[1];
    // Li's tension rule (Li2013::tension(), clipped by default, as grft's Li3D): a stress that
    // pulls the face outward (k . n > 0) loses its normal part. Before session 20 this version
    // had no rule, and its 1.28e-2 difference from grft's clipped law was that rule alone.
    const double kn = k[0] * n[0] + k[1] * n[1] + k[2] * n[2];
    if (li.tension() == grft::TensionRule::clipped && kn > 0.0)
      for (int c = 0; c < 3; ++c) k[c] -= kn * n[c];
  }
};

struct RftNaive {
  grft::Rft3D law = grft::Rft3D();
  void operator()(const double* n, const double* v, double* k) const {
    const double vh = std::hypot(v[0], v[1]);
    const double r[2] = {v[0] / vh, v[1] / vh}, th[2] = {-r[1], r[0]};
    const double nr0 = n[0] * r[0] + n[1] * r[1];
    const double nr = std::abs(nr0) <= 1e-12 ? 0.0 : nr0;
    const double nz = std::abs(n[2]) <= 1e-12 ? 0.0 : n[2];
    double beta;
    if (nr >= 0 && nz >= 0) beta = -std::acos(nz);
    else if (nr >= 0) beta = grft::kPi - std::acos(nz);
    else if (nz >= 0) beta = std::acos(nz);
    else beta = -grft::kPi + std::acos(nz);
    double gamma = std::acos(std::min(1.0, vh));
    if (v[2] > 0) gamma = -gamma;
    const double psi = std::atan2(n[0] * th[0] + n[1] * th[1], nr0);
    const auto a = grft::Rft3D::generic(beta, gamma, psi);
    const double g[3] = {a[0] * r[0] + a[1] * th[0], a[0] * r[1] + a[1] * th[1], a[2]};
    const double an = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
    const double t[3] = {g[0] - an * n[0], g[1] - an * n[1], g[2] - an * n[2]};
    const double tn = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    const double mu = law.parameters().mu_surface;
    const double cap = tn > mu * std::abs(an) ? mu * std::abs(an) / tn : 1.0;
    for (int c = 0; c < 3; ++c) k[c] = law.xi_n() * (an * n[c] + cap * t[c]);
  }
};

}  // namespace bench
