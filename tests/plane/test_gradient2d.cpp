#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "grft/error.hpp"
#include "grft/plane/gradient2d.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Vector2d;

namespace {
const PlateTable& wedge() { return test::wedge_table(); }
Vector2d force(const Polygon2& p, const Placement2D& at) {
  const Wrench2D w = integrate(Medium2D(wedge()), p, at);
  return {w.Fx, w.Fz};
}
// Whether moving vertex i by ~h could flip an adjacent edge's leading state (n_x near 0):
// a jump, where no finite difference means anything.
bool near_switch(const Polygon2& p, std::size_t i) {
  const std::size_t n = p.vertices.size();
  for (std::size_t e : {(i + n - 1) % n, i}) {
    const Vector2d d = p.vertices[(e + 1) % n] - p.vertices[e];
    if (std::abs(d.y()) < 1e-4 * d.norm()) return true;
  }
  return false;
}
}  // namespace

TEST_CASE("gradient: vertex, depth and pitch derivatives against central differences", "[gradient2d]") {
  // Central differences with step h = 1e-7 m: truncation error ~h^2 F''' ~ 1e-12 relative,
  // rounding ~1e-16 F / h ~ 1e-9 relative to |F| / (1 m); the named tolerance, 1e-6 of the
  // gradient's largest entry plus 1e-8 N/m, leaves room for both.
  const double D = 0.0254, h = 1e-7;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  int checked = 0;
  for (const auto& cs :
       {CrossSection::cylinder(D), CrossSection::half_cylinder(D), CrossSection::ellipse(0.04, 0.015)}) {
    Polygon2 p = cs.discretise(48);
    for (auto& v : p.vertices) v += Vector2d(U(rng), U(rng)) * 2e-4;  // generic: no edge exactly vertical
    for (double depth : {0.04, 0.3 * D}) {  // submerged, and cut by the free surface
      INFO(cs.name() << " at depth " << depth);
      const Placement2D at{depth, 0.1};
      const ForceGradient2D g = integrate_gradient(wedge(), p, at);
      const Vector2d F = force(p, at);
      CHECK(g.wrench.Fx == F.x());
      CHECK(g.wrench.Fz == F.y());
      double scale = 0;
      for (const auto& m : g.dF_dvertex) scale = std::max(scale, m.cwiseAbs().maxCoeff());
      const double tol = 1e-6 * scale + 1e-8;
      for (std::size_t i = 0; i < p.vertices.size(); ++i) {
        if (near_switch(p, i)) continue;
        for (int c = 0; c < 2; ++c) {
          Polygon2 q1 = p, q2 = p;
          q1.vertices[i][c] += h;
          q2.vertices[i][c] -= h;
          const Vector2d fd = (force(q1, at) - force(q2, at)) / (2 * h);
          CHECK((g.dF_dvertex[i].col(c) - fd).cwiseAbs().maxCoeff() < tol);
          ++checked;
        }
      }
      const Vector2d fdd = (force(p, {depth + h, 0.1}) - force(p, {depth - h, 0.1})) / (2 * h);
      CHECK((g.dF_ddepth - fdd).cwiseAbs().maxCoeff() < 1e-6 * g.dF_ddepth.norm() + 1e-8);
      auto turned = [&](double t) {
        Polygon2 q = p;
        for (auto& v : q.vertices)
          v = Vector2d(std::cos(t) * v.x() - std::sin(t) * v.y(), std::sin(t) * v.x() + std::cos(t) * v.y());
        return force(q, at);
      };
      const double ht = 1e-6;  // rad
      const Vector2d fdp = (turned(ht) - turned(-ht)) / (2 * ht);
      CHECK((g.dF_dpitch - fdp).cwiseAbs().maxCoeff() < 1e-6 * g.dF_dpitch.norm() + 1e-8);
    }
  }
  CHECK(checked > 400);
}

TEST_CASE("gradient: a submerged square rod in closed form", "[gradient2d]") {
  // Only the front face (alpha = 90 deg) leads: F = l k(90) s d, so dF/d depth = l s k(90)
  // exactly, and moving the front face's two vertices forward changes nothing (same length,
  // same depths, same angle).
  const double s = 0.0254, l = 0.1;
  const Polygon2 sq = CrossSection::square(s).discretise(4);
  const ForceGradient2D g = integrate_gradient(wedge(), sq, {0.05, l});
  const auto k = wedge().horizontal_per_depth(3.141592653589793 / 2);
  CHECK(g.dF_ddepth.x() == Approx(l * s * k[0]).epsilon(1e-12));
  CHECK(g.dF_ddepth.y() == Approx(l * s * k[1]).epsilon(1e-12));
  Eigen::Matrix2d front_x = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < sq.vertices.size(); ++i)
    if (sq.vertices[i].x() > 0) front_x += g.dF_dvertex[i];
  CHECK(std::abs(front_x(0, 0)) < 1e-9 * std::abs(g.wrench.Fx) / s);
  // Bad input is refused like integrate() refuses it.
  CHECK_THROWS_AS(integrate_gradient(wedge(), sq, {0.05, -1.0}), InputError);
}
