#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "grft/body/adaptive3d.hpp"
#include "grft/error.hpp"
#include "grft/body/reference3d.hpp"
#include "grft/media/wedge_model.hpp"

using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace P = grft::primitives;

TEST_CASE("tolerance 3D: the error estimate bounds the true error on the primitives", "[adaptive3d]") {
  // Against the quadrature over the exact surface (reference3d), for the three laws, a sphere
  // half and wholly submerged and a tilted, yawed capped cylinder (whose leading boundary cuts
  // across the facets: first-order convergence, the hardest case for an estimate).
  const Medium3D laws[] = {PlateTable3D(WedgeModel().to_table(1.0)), Li3D(), Rft3D()};
  const double R = 0.02, D = 0.0254, L = 0.1;
  const Matrix3d tilt =
      (Eigen::AngleAxisd(0.4, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.5, Vector3d::UnitX())).toRotationMatrix();
  Twist V;
  V.v_WB = Vector3d(0.1, 0, 0);
  // References at 1e-7 per integral: far below the 4e-3 and 1e-2 targets checked here.
  Quadrature3DOptions q;
  q.rel_tol = 1e-7;
  int checked = 0;
  for (const Medium3D& law : laws)
    for (int body = 0; body < 3; ++body) {
      Pose X;
      Vector3d ref;
      std::function<TriMesh(int)> mesh_at;
      if (body < 2) {
        const double d = body == 0 ? 0.0 : 0.05;
        X.p_WB = Vector3d(0, 0, -d);
        ref = reference_sphere_force(law, R, d, V.v_WB, q);
        mesh_at = [R](int n) { return P::sphere(R, n, n / 2 + 1); };
      } else {
        X.R_WB = tilt;
        X.p_WB = Vector3d(0, 0, -0.05);
        ref = reference_cylinder_force(law, D, L, tilt * Vector3d::UnitY(), 0.05, V.v_WB, q);
        mesh_at = [D, L](int n) { return P::cylinder(D, L, n); };
      }
      for (double tol : {1e-2, 4e-3}) {
        INFO("law " << law.index() << ", body " << body << ", tol " << tol);
        const AdaptiveResult3D a = evaluate_to_tolerance(mesh_at, law, X, V, {}, tol);
        const double truth = (a.wrench.F - ref).norm() / ref.norm();
        INFO("resolution " << a.resolution << ", estimate " << a.error_estimate << ", true error " << truth);
        REQUIRE(a.converged);
        CHECK(a.error_estimate <= tol);
        CHECK(truth <= a.error_estimate);  // the estimate is an upper bound
        ++checked;
      }
    }
  CHECK(checked == 18);
}

TEST_CASE("tolerance 3D: exact bodies stop at once, bad targets are refused", "[adaptive3d]") {
  // A translating box: flat faces, stress constant on each, depth linear: exact at any cell,
  // so the three first resolutions agree to rounding and the estimate is at that level.
  const Medium3D law = Rft3D();
  Pose X;
  X.p_WB = Vector3d(0, 0, -0.05);
  Twist V;
  V.v_WB = Vector3d(0.1, 0.02, 0);
  const auto box = [](int n) { return P::box(0.03, 0.1, 0.02, 0.02 / n); };
  const AdaptiveResult3D a = evaluate_to_tolerance(box, law, X, V, {}, 1e-6, 1);
  CHECK(a.converged);
  CHECK(a.resolution == 4);
  CHECK(a.error_estimate < 1e-12);
  CHECK_THROWS_AS(evaluate_to_tolerance(box, law, X, V, {}, 0.0), InputError);
  CHECK_THROWS_AS(evaluate_to_tolerance(box, law, X, V, {}, 1.5), InputError);
  CHECK_THROWS_AS(evaluate_to_tolerance(box, law, X, V, {}, 1e-3, 8, 16), InputError);
  // A body above the surface feels nothing: exact, estimate 0.
  X.p_WB = Vector3d(0, 0, 1.0);
  const AdaptiveResult3D b = evaluate_to_tolerance(box, law, X, V, {}, 1e-3, 1);
  CHECK(b.converged);
  CHECK(b.wrench.F.norm() == 0.0);
  // An unreachable target reports converged = false with its estimate, never a silent pass.
  X.p_WB = Vector3d(0, 0, -0.05);
  const auto sphere = [](int n) { return P::sphere(0.02, n, n / 2 + 1); };
  const AdaptiveResult3D c = evaluate_to_tolerance(sphere, law, X, V, {}, 1e-9, 16, 64);
  CHECK_FALSE(c.converged);
  CHECK(c.error_estimate > 1e-9);
}
