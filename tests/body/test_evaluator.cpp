#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/body/gradient3d.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/plane/reference2d.hpp"
#include "grft/body/reference3d.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace P = grft::primitives;

namespace {
const PlateTable& wedge() { return test::wedge_table(); }
Wrench3D run(const TriMesh& m, const Medium3D& med, const Pose& X, const Twist& V, EvalOptions o = {},
             SurfaceOptions so = {}) {
  const Evaluator ev(std::make_shared<const Surface>(m, so), med);
  auto ws = ev.make_workspace();
  return ev.evaluate(X, V, o, ws);
}
Pose at(double x, double y, double z, const Matrix3d& R = Matrix3d::Identity()) {
  Pose p;
  p.R_WB = R;
  p.p_WB = Vector3d(x, y, z);
  return p;
}
Twist moving(const Vector3d& v, const Vector3d& w = Vector3d::Zero()) {
  Twist t;
  t.v_WB = v;
  t.w_WB = w;
  return t;
}
Matrix3d yaw(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }
}  // namespace

TEST_CASE("3D: a long rod meshed in 3D gives the 2D engine's result times its length", "[evaluator][2d3d]") {
  const double D = 0.0254, L = 0.1, depth = 0.04;
  for (const auto& cs : {CrossSection::cylinder(D), CrossSection::square(D), CrossSection::half_cylinder(D)}) {
    INFO(cs.name());
    const TriMesh m = P::extrude(cs, L, 128, 4);
    const Wrench2D w2 = integrate(wedge(), cs.discretise(128), {depth, L});
    // Table law: end caps (n = +-y) feel nothing by the projection rule, so the match is exact
    // up to the 3D table's resampling (<= 1e-5 relative).
    const Wrench3D w3 = run(m, PlateTable3D(wedge()), at(0, 0, -depth), moving({0.1, 0, 0}));
    CHECK(w3.F.x() == Approx(w2.Fx).epsilon(1e-5));
    CHECK(w3.F.z() == Approx(w2.Fz).epsilon(1e-5));
    CHECK(std::abs(w3.F.y()) < 1e-12 * std::abs(w2.Fx));
    // Li via Treers: the caps (n = +-y) have n . v = 0 and do not lead under the strict rule,
    // so again the 2D law times L; the residual is f23(1) = 1 from a 1025-node table.
    const Li2013 li2;
    const Wrench2D l2 = integrate(li2, cs.discretise(128), {depth, L});
    const Wrench3D l3 = run(m, Li3D(li2), at(0, 0, -depth), moving({0.1, 0, 0}));
    CHECK(l3.F.x() == Approx(l2.Fx).epsilon(2e-6));
    CHECK(l3.F.z() == Approx(l2.Fz).epsilon(2e-6));
    // Both engines take the exact depth-weighted lever arm: the torques agree to resampling.
    const Wrench3D t3 = run(m, PlateTable3D(wedge()), at(0, 0, -depth), moving({0.1, 0, 0}));
    CHECK(std::abs(t3.M.y() - w2.My) < 1e-5 * std::abs(w2.Fx) * D);
  }
}

TEST_CASE("3D: horizontal shifts and turns about the vertical move the wrench with the body",
          "[evaluator][invariance]") {
  const TriMesh m = P::cone(0.02, 0.05, 48, 6);
  Matrix3d tilt =
      (Eigen::AngleAxisd(0.4, Vector3d::UnitX()) * Eigen::AngleAxisd(-0.3, Vector3d::UnitY())).toRotationMatrix();
  const Medium3D media[] = {PlateTable3D(wedge()), Li3D(), Rft3D(), Generic3D(test::dem_generic())};
  std::mt19937 g(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& med : media) {
    const Vector3d v0(0.1, 0.03, 0.0), w0(0, 0, 0.8);
    const Wrench3D ref = run(m, med, at(0, 0, -0.01, tilt), moving(v0, w0));
    for (int k = 0; k < 5; ++k) {
      const Matrix3d Y = yaw(kPi * u(g));
      const Vector3d shift(u(g), u(g), 0);
      const Wrench3D w = run(m, med, at(shift.x(), shift.y(), -0.01, Y * tilt), moving(Y * v0, Y * w0));
      const double scale = ref.F.norm();
      CHECK((w.F - Y * ref.F).norm() <= 1e-9 * scale);
      CHECK((w.M - Y * ref.M).norm() <= 1e-9 * scale * 0.05);
      CHECK(w.leading == ref.leading);
    }
  }
}

TEST_CASE("3D: mirror across the vertical plane of motion flips F_y, M_x, M_z only", "[evaluator][invariance]") {
  TriMesh m = P::ellipsoid(0.03, 0.015, 0.01, 48, 24);
  const Matrix3d R =
      (Eigen::AngleAxisd(0.5, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Vector3d::UnitX())).toRotationMatrix();
  for (auto& v : m.vertices) v = R * v;
  TriMesh mm = m;  // mirror y -> -y; reverse faces to stay outward
  for (auto& v : mm.vertices) v.y() = -v.y();
  for (auto& f : mm.faces) std::swap(f[1], f[2]);
  for (const Medium3D& med : {Medium3D(PlateTable3D(wedge())), Medium3D(Li3D()), Medium3D(Rft3D()),
                              Medium3D(Generic3D(test::dem_generic()))}) {
    const Wrench3D a = run(m, med, at(0, 0, -0.005), moving({0.1, 0, 0}));
    const Wrench3D b = run(mm, med, at(0, 0, -0.005), moving({0.1, 0, 0}));
    const double s = a.F.norm();
    CHECK(b.F.x() == Approx(a.F.x()).epsilon(1e-12));
    CHECK(b.F.y() == Approx(-a.F.y()).margin(1e-12 * s));
    CHECK(b.F.z() == Approx(a.F.z()).epsilon(1e-12));
    CHECK(b.M.x() == Approx(-a.M.x()).margin(1e-12 * s));
    CHECK(b.M.y() == Approx(a.M.y()).margin(1e-12 * s));
    CHECK(b.M.z() == Approx(-a.M.z()).margin(1e-12 * s));
    // The table law acts in the plane of motion only (F_y = 0 by its projection rule); the
    // others feel the body's asymmetry, so the check is not trivially satisfied.
    if (!std::holds_alternative<PlateTable3D>(med)) CHECK(std::abs(a.F.y()) > 1e-6 * s);
    CHECK(std::abs(a.M.z()) > 1e-9 * s);
  }
}


TEST_CASE("3D: a half-submerged sphere converges to quadrature over the exact sphere", "[evaluator][convergence]") {
  const double R = 0.02;
  const Rft3D rft;
  const Li3D li;
  const Vector3d ref_rft = reference_sphere_force(rft, R, 0.0, {0.1, 0, 0}),
                 ref_li = reference_sphere_force(li, R, 0.0, {0.1, 0, 0});
  REQUIRE(ref_rft.allFinite());
  REQUIRE(ref_li.allFinite());
  double prev_rft = 1, prev_li = 1;
  for (int seg : {32, 64, 128}) {
    const TriMesh m = P::sphere(R, seg, seg / 2 + 1);
    const Wrench3D a = run(m, rft, at(0, 0, 0), moving({0.1, 0, 0}));
    const Wrench3D b = run(m, li, at(0, 0, 0), moving({0.1, 0, 0}));
    const double ea = (a.F - ref_rft).norm() / ref_rft.norm(), eb = (b.F - ref_li).norm() / ref_li.norm();
    INFO("segments " << seg << ": rel. error 3D-RFT " << ea << ", Li " << eb);
    // Second-order: the error falls about 4x per doubling; 2.5x is the floor allowed here.
    CHECK(ea < prev_rft / 2.5);
    CHECK(eb < prev_li / 2.5);
    prev_rft = ea;
    prev_li = eb;
  }
  CHECK(prev_rft < 2e-3);
  CHECK(prev_li < 2e-3);
}

TEST_CASE("3D: the cylinder quadrature reference against the 2D quadrature and the mesh sum",
          "[evaluator][reference]") {
  const double D = 0.0254, L = 0.1, depth = 0.05;
  // Axis along y, motion along x, plate-table law: the caps (n = +-y) do not lead, so the 3D
  // quadrature over the exact side is the 2D quadrature over the exact circle times L. Both are
  // adaptive to 1e-9; 1e-7 allows the 3D table's resampling (2049-point diamond-angle grid).
  const PlateTable3D table(wedge());
  const Vector3d q3 = reference_cylinder_force(table, D, L, Vector3d::UnitY(), depth, {0.1, 0, 0});
  const Wrench2D q2 = integrate_reference(wedge(), CrossSection::cylinder(D), {depth, L});
  CHECK(q3.x() == Approx(q2.Fx).epsilon(2e-5));
  CHECK(q3.z() == Approx(q2.Fz).epsilon(2e-5));
  CHECK(std::abs(q3.y()) < 1e-9 * std::abs(q2.Fx));
  // Tilted, yawed axis under the three laws: the mesh sum converges to the reference. The
  // leading boundary n . v = 0 runs across the facets here (not along mesh edges), and a facet
  // it cuts is counted whole or not at all, so the error is first order in the segment count
  // (second order when the boundary falls on edges, as for the untilted rod); Li's speed
  // fraction is steep next to that boundary and 3D-RFT jumps at the rim n_z = 0. Named floor:
  // over three doublings (32 -> 256) the error must fall at least 5x (first order gives 8x; the
  // measured ratios are 8.4x for 3D-RFT, 18x Li, 44x table), and end below 1e-3.
  const Matrix3d R =
      (Eigen::AngleAxisd(0.4, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.5, Vector3d::UnitX())).toRotationMatrix();
  const Vector3d axis = R * Vector3d::UnitY();
  for (const Medium3D& law : {Medium3D(table), Medium3D(Li3D()), Medium3D(Rft3D())}) {
    Vector3d ref_err;
    const Vector3d ref = reference_cylinder_force(law, D, L, axis, depth, {0.1, 0, 0}, {}, &ref_err);
    REQUIRE(ref.allFinite());
    CHECK(ref_err.norm() < 1e-6 * ref.norm());  // the reference is far better than what it measures
    std::vector<double> e;
    for (int seg : {32, 64, 128, 256}) {
      const Evaluator ev(std::make_shared<const Surface>(P::cylinder(D, L, seg, 8)), law);
      auto ws = ev.make_workspace();
      const Wrench3D w = ev.evaluate(at(0, 0, -depth, R), moving({0.1, 0, 0}), {}, ws);
      e.push_back((w.F - ref).norm() / ref.norm());
    }
    INFO("law " << law.index() << ": rel. errors at 32..256 segments " << e[0] << ' ' << e[1] << ' ' << e[2] << ' '
                << e[3]);
    CHECK(e[3] < e[0] / 5);
    CHECK(e[3] < 1e-3);
  }
  // Bad arguments are refused with a message, never a NaN.
  CHECK_THROWS_AS(reference_cylinder_force(table, D, L, axis, 0.01, {0.1, 0, 0}), InputError);
  CHECK_THROWS_AS(reference_cylinder_force(table, D, L, axis, depth, {0, 0, 0}), InputError);
  CHECK_THROWS_AS(reference_sphere_force(table, 0.01, -0.02, {0.1, 0, 0}), InputError);
}

TEST_CASE("3D: the sphere reference, deeper than the radius, against the fully submerged mesh",
          "[evaluator][reference]") {
  // Once the sphere is wholly under the surface the depth is affine in the centre depth d at
  // every point, so F(d) is affine: the second difference over three submerged depths is zero
  // to the quadrature tolerance (1e-7 per integral; 1e-6 allows their sum). This checks the
  // closed-form submerged band (t >= 1 everywhere) against the partial-band code path below.
  // Li 2013 (the cheapest law to integrate) at relative tolerance 1e-7 per integral.
  const Li3D li;
  Quadrature3DOptions q;
  q.rel_tol = 1e-7;
  const double R = 0.02;
  const Vector3d f1 = reference_sphere_force(li, R, 0.03, {0.1, 0, 0}, q);
  const Vector3d f2 = reference_sphere_force(li, R, 0.05, {0.1, 0, 0}, q);
  const Vector3d f3 = reference_sphere_force(li, R, 0.07, {0.1, 0, 0}, q);
  CHECK((f3 - 2 * f2 + f1).norm() < 1e-6 * f2.norm());
  // At 0.019 m the top h = 1 mm is dry. The affine extension from the submerged depths counts
  // that cap with negative depth (a force against the drag); clipping removes it, so the drag
  // grows, by at most max|k| times the leading half of the cap's depth moment, pi R h^2 / 2
  // (Archimedes: dA = 2 pi R dz on a sphere).
  const double h = 0.001;
  const Vector3d f0 = reference_sphere_force(li, R, R - h, {0.1, 0, 0}, q);
  const Vector3d lin = f1 + (R - h - 0.03) / 0.02 * (f2 - f1);
  double kmax = 0;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 400; ++j) {
      const double phi = kPi / 2 * i / 200, psi = 2 * kPi * j / 400;
      const Stress3 k =
          li.stress(std::cos(phi), std::sin(phi) * std::cos(psi), std::sin(phi) * std::sin(psi), 1.0, 0.0, 0.0);
      kmax = std::max(kmax, std::sqrt(k.x * k.x + k.y * k.y + k.z * k.z));
    }
  CHECK(f0.x() < lin.x());
  CHECK((f0 - lin).norm() <= 1.05 * kmax * kPi * R * h * h / 2);  // 5%: kmax is sampled
}

TEST_CASE("3D: a box crossing the free surface against a hand-computed case", "[evaluator][clipping]") {
  // Box lx x ly x lz, centre on the surface, moving +x, table law: only the front face leads;
  // its submerged half feels k(90) ly int_0^{lz/2} depth dz = k ly (lz/2)^2 / 2. The coarse
  // cell makes the face's triangles cross the surface, so the clip path is what is tested.
  const double lx = 0.03, ly = 0.1, lz = 0.02;
  const auto k = wedge().horizontal_per_depth(kPi / 2);
  for (double cell : {1.0, 0.0071}) {
    const Wrench3D w = run(P::box(lx, ly, lz, cell), PlateTable3D(wedge()), at(0, 0, 0), moving({0.2, 0, 0}));
    INFO("cell " << cell);
    CHECK(w.F.x() == Approx(k[0] * ly * lz * lz / 8).epsilon(1e-5));
    CHECK(w.F.z() == Approx(k[1] * ly * lz * lz / 8).epsilon(1e-5));
    CHECK(w.clipped > 0);
    // Torque about the centre: the face's load grows linearly with depth over [0, lz/2], so it
    // acts at x = lx/2, z = -lz/3. Clipped and whole elements both carry the exact
    // depth-weighted lever arm, so the torque is exact at any cell size.
    const double My = (-lz / 3) * w.F.x() - (lx / 2) * w.F.z();
    CHECK(w.M.y() == Approx(My).epsilon(1e-5));
  }
  // Resting on the surface from above, or above it: nothing.
  CHECK(run(P::box(lx, ly, lz, 0.01), Rft3D(), at(0, 0, lz / 2), moving({0.2, 0, 0})).F.norm() == 0.0);
  CHECK(run(P::box(lx, ly, lz, 0.01), Rft3D(), at(0, 0, 1.0), moving({0.2, 0, 0})).F.norm() == 0.0);
}

TEST_CASE("3D: the leading rule per model: faces parallel to the motion", "[evaluator][convention]") {
  // A submerged box moving along x: under the strict rule (table, Li) only the front face
  // leads; under 3D-RFT's inclusive rule (n . v >= 0) the four side faces count too.
  const TriMesh m = P::box(0.04, 0.04, 0.04, 1.0);  // 2 triangles per face
  const Wrench3D t = run(m, PlateTable3D(wedge()), at(0, 0, -0.1), moving({0.1, 0, 0}));
  const Wrench3D r = run(m, Rft3D(), at(0, 0, -0.1), moving({0.1, 0, 0}));
  CHECK(t.leading == 2);
  CHECK(r.leading == 10);
}

TEST_CASE("3D: rotation gives each element its own velocity", "[evaluator][motion]") {
  // A vertical paddle spinning about the vertical axis through its centre: the two halves
  // push opposite ways, so the horizontal force cancels and the torque resists the spin (the
  // lift of the two halves adds up: F_z does not cancel).
  const TriMesh m = P::box(0.002, 0.06, 0.03, 0.005);
  for (const Medium3D& med : {Medium3D(Li3D()), Medium3D(Rft3D()), Medium3D(Generic3D(test::dem_generic()))}) {
    const Wrench3D w = run(m, med, at(0, 0, -0.05), moving({0, 0, 0}, {0, 0, 2.0}));
    CHECK(std::hypot(w.F.x(), w.F.y()) < 1e-9 * std::abs(w.M.z()) / 0.03);
    CHECK(w.M.z() < 0);
    CHECK(w.leading > 0);
  }
}

TEST_CASE("3D: a spinning body's elements near its axis are at rest as the plain per-face sum says",
          "[evaluator][motion]") {
  // A submerged sphere spun about the vertical through its centre with a speed floor of
  // 1 mm/s at 1 rad/s: the triangles at the poles have centroids within 1 mm of the axis and
  // feel nothing, and the state is flagged. The prefilter tests each centroid's velocity in the
  // body frame, the kernel in the world frame: an element at rest must stay a candidate, so
  // that the kernel counts it. Reference: wrench_jacobian (every face on its own, no spans),
  // leading counts and flags exact, the wrench to summation rounding: the 3D-RFT, which the
  // hot path evaluates without resampling (the culling test's 1e-11).
  // Li (a strict leading rule) for the counts and flags as well.
  const TriMesh m = P::sphere(0.02, 100, 51);
  EvalOptions opt;
  opt.speed_floor = 1e-3;
  const Matrix3d R = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Pose X = at(0, 0, -0.05);
  for (const Medium3D& med : {Medium3D(Rft3D()), Medium3D(Li3D())})
  for (const Vector3d& v : {Vector3d(0, 0, 0), Vector3d(0.01, 0, -0.005)}) {
    INFO("law " << med.index() << ", v = " << v.transpose());
    const Evaluator ev(std::make_shared<const Surface>(m), med);
    auto ws = ev.make_workspace();
    // The axis through the poles in the body frame (the sphere's z), turned with the body.
    X.R_WB = R;
    const Twist V = moving(v, R * Vector3d(0, 0, 1.0));
    const Wrench3D w = ev.evaluate(X, V, opt, ws);
    const Wrench3D ref = wrench_jacobian(m, med, X, V, opt, false).wrench;
    CHECK(w.leading == ref.leading);
    CHECK(w.flags == ref.flags);
    if (v.norm() == 0.0) CHECK((w.flags & kSpeedBelowFloor));
    if (std::holds_alternative<Li3D>(med)) continue;
    // Spinning in place, the elements' forces cancel in F and add up in M: F's scale is then
    // M over the radius.
    const double scale_F = std::max(ref.F.norm(), ref.M.norm() / 0.02);
    CHECK((w.F - ref.F).norm() <= 1e-11 * scale_F);
    CHECK((w.M - ref.M).norm() <= 1e-11 * ref.M.norm());
  }
}

TEST_CASE("3D: a turned mesh in float32 (an STL's precision) feels the double mesh's force (issue 38)",
          "[evaluator][mesh]") {
  // A box turned 30 deg about z (and tilted 0.2 rad about x), its vertices rounded to float as
  // an STL or MuJoCo stores them, dragged along its own x axis: its side faces are parallel to
  // the motion and its front face vertical, both within the rounding's normal error (3-4e-7)
  // of a tie. Before the slack, the rounding flipped them: Li 2013 and the generic table's
  // force moved by 31-191% and the 3D-RFT's by up to 41%. Reference: the same turned box in
  // double. Tolerance 1e-6: the float rounding of the positions (2^-24 relative) moves the
  // loads and levers by about 2e-8 (measured), and no face may change sides.
  const TriMesh box = P::box(0.04, 0.04, 0.01, 0.005);
  for (double tilt : {0.0, 0.2}) {
    const Matrix3d Rm =
        (Eigen::AngleAxisd(0.5236, Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, Vector3d::UnitX())).toRotationMatrix();
    TriMesh turned = box, turned32 = box;
    for (std::size_t i = 0; i < box.vertices.size(); ++i) {
      turned.vertices[i] = Rm * box.vertices[i];
      for (int k = 0; k < 3; ++k) turned32.vertices[i][k] = static_cast<float>(turned.vertices[i][k]);
    }
    CHECK(coordinate_precision(turned) == 0.0);
    CHECK(coordinate_precision(turned32) > 0.0);
    const Twist V = moving(Rm * Vector3d(0.1, 0, 0));
    const Pose X = at(0, 0, -0.02);
    for (const Medium3D& med : {Medium3D(Li3D()), Medium3D(Rft3D()), Medium3D(Generic3D(test::dem_generic())),
                                Medium3D(PlateTable3D(wedge()))}) {
      INFO("tilt " << tilt << ", law " << med.index());
      const Wrench3D a = run(turned, med, X, V), b = run(turned32, med, X, V);
      REQUIRE(a.leading > 0);
      CHECK(a.leading == b.leading);
      CHECK((a.F - b.F).norm() <= 1e-6 * a.F.norm());
      CHECK((a.M - b.M).norm() <= 1e-6 * a.M.norm());
      // The per-face sum (wrench_jacobian's value) takes the same slack.
      const Wrench3D ref = wrench_jacobian(turned32, med, X, V, {}, false).wrench;
      CHECK(ref.leading == b.leading);
    }
  }
}

TEST_CASE("3D: the coordinate precision and each face's normal slack", "[evaluator][mesh]") {
  // Float data: 2^-24 of the largest |coordinate|; double data: 0 (no slack). The slack of a
  // right triangle of legs L: eps (2 + sqrt 2) L / (L^2 / 2) = 2 (2 + sqrt 2) eps / L.
  TriMesh m = P::box(0.03, 0.02, 0.01, 0.01);
  CHECK(coordinate_precision(m) == 0.0);
  for (auto& v : m.vertices)
    for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(v[k]);
  // The box spans +-0.015 m in x, rounded to float.
  CHECK(coordinate_precision(m) == static_cast<double>(static_cast<float>(0.015)) * 0x1p-24);
  const double L = 0.002, eps = 1e-9;
  CHECK(normal_slack(Vector3d(0, 0, 0), Vector3d(L, 0, 0), Vector3d(0, L, 0), eps) ==
        Approx(2 * (2 + std::sqrt(2.0)) * eps / L).epsilon(1e-12));
  CHECK(normal_slack(Vector3d(0, 0, 0), Vector3d(L, 0, 0), Vector3d(0, L, 0), 0.0) == 0.0);
  CHECK(normal_slack(Vector3d(0, 0, 0), Vector3d(L, 0, 0), Vector3d(2 * L, 0, 0), eps) == 0.0);  // no area
}

TEST_CASE("3D: degenerate states are flagged, never thrown or NaN", "[evaluator][errors]") {
  const Evaluator ev(std::make_shared<const Surface>(P::sphere(0.01, 16, 9)), Rft3D());
  auto ws = ev.make_workspace();
  Twist V = moving({0.1, 0, 0});
  Pose X = at(0, 0, -0.02);
  X.p_WB.x() = std::nan("");
  Wrench3D w = ev.evaluate(X, V, {}, ws);
  CHECK((w.flags & kNonFiniteInput));
  CHECK(w.F.norm() == 0.0);
  // At rest: the direction of motion is undefined; by the named regularisation, no force.
  w = ev.evaluate(at(0, 0, -0.02), moving({0, 0, 0}), {}, ws);
  CHECK((w.flags & kSpeedBelowFloor));
  CHECK(w.F.norm() == 0.0);
  // Just above the floor the force is the full quasi-static force (speed-independent).
  const Wrench3D slow = ev.evaluate(at(0, 0, -0.02), moving({2e-9, 0, 0}), {}, ws);
  const Wrench3D fast = ev.evaluate(at(0, 0, -0.02), moving({2.0, 0, 0}), {}, ws);
  CHECK((slow.F - fast.F).norm() <= 1e-12 * fast.F.norm());
  // A matrix that is not a rotation (scaled, or a reflection) is refused, not used.
  Pose S = at(0, 0, -0.02);
  S.R_WB *= 1.01;
  CHECK((ev.evaluate(S, moving({0.1, 0, 0}), {}, ws).flags & kBadRotation));
  S.R_WB = Eigen::Matrix3d::Identity();
  S.R_WB(2, 2) = -1;
  CHECK((ev.evaluate(S, moving({0.1, 0, 0}), {}, ws).flags & kBadRotation));
  // Finite but enormous values overflow: a zero wrench, flagged, never inf or NaN.
  const Wrench3D big = ev.evaluate(at(0, 0, -1.7e308), moving({0.1, 0, 0}), {}, ws);
  CHECK((big.flags & kOverflow));
  CHECK(big.F.norm() == 0.0);
  // A horizontal-only law moved vertically says so.
  const Evaluator et(std::make_shared<const Surface>(P::sphere(0.01, 16, 9)), PlateTable3D(wedge()));
  auto wt = et.make_workspace();
  CHECK((et.evaluate(at(0, 0, -0.02), moving({0.1, 0, -0.05}), {}, wt).flags & kOutsideModel));
  CHECK_FALSE((et.evaluate(at(0, 0, -0.02), moving({0.1, 0, 0}), {}, wt).flags & kOutsideModel));
  // A workspace made for another surface of the same sizes (the sphere scaled: other radii,
  // which the workspace copies) is refused, not used; evaluators sharing a surface share
  // workspaces.
  TriMesh big_sphere = P::sphere(0.01, 16, 9);
  for (auto& v : big_sphere.vertices) v *= 2.0;
  const auto shared = std::make_shared<const Surface>(P::sphere(0.01, 16, 9));
  const Evaluator e_big(std::make_shared<const Surface>(big_sphere), Rft3D()), e_a(shared, Rft3D()),
      e_b(shared, Li3D());
  auto w_big = e_big.make_workspace(), w_a = e_a.make_workspace();
  REQUIRE(e_big.surface().size() == ev.surface().size());
  const Wrench3D mixed = ev.evaluate(at(0, 0, -0.02), moving({0.1, 0, 0}), {}, w_big);
  CHECK((mixed.flags & kNonFiniteInput));
  CHECK(mixed.F.norm() == 0.0);
  const Wrench3D own = e_b.evaluate(at(0, 0, -0.02), moving({0.1, 0, 0}), {}, w_a);
  CHECK(own.flags == kEvalOk);
  CHECK(own.F.norm() > 0.0);
}

TEST_CASE("3D: torque about another point, per-element output and batch agree", "[evaluator]") {
  // Each law translating horizontally (the motion-frame kernel), translating with a vertical
  // part (Li and the 3D-RFT: the general kernel; the table: the motion-frame kernel) and
  // spinning (the general kernel), tilted and cut by the surface.
  const Medium3D media[4] = {PlateTable3D(wedge()), Li3D(), Rft3D(), Generic3D(test::dem_generic())};
  const Pose X = at(0.1, 0.2, -0.005, Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  for (int m = 0; m < 4; ++m)
    for (const Twist& V : {moving({0.1, 0.02, 0.0}), moving({0.1, 0.02, m == 0 ? 0.0 : -0.01}),
                           moving({0.1, 0.02, 0.0}, {0.3, -0.2, 1.0})}) {
      INFO("law " << m << ", v_z " << V.v_WB.z() << ", spinning " << (V.w_WB.norm() > 0));
      const Evaluator ev(std::make_shared<const Surface>(P::ellipsoid(0.03, 0.02, 0.01, 32, 17)), media[m]);
      auto ws = ev.make_workspace(true);
      const Wrench3D w = ev.evaluate(X, V, {}, ws);
      REQUIRE(w.clipped > 0);
      EvalOptions o;
      o.moment_point = Vector3d(1, -2, 0.5);
      auto ws2 = ev.make_workspace();
      const Wrench3D q = ev.evaluate(X, V, o, ws2);
      // M_q = M_p + (p - q) x F: rounding of sums whose terms are |F| times 2 m levers.
      CHECK((q.M - w.about(*o.moment_point).M).norm() <= 1e-12 * w.F.norm() * 3);
      Vector3d sum(0, 0, 0);
      for (std::size_t i = 0; i < ev.surface().size(); ++i) sum += Vector3d(ws.fx()[i], ws.fy()[i], ws.fz()[i]);
      CHECK((sum - w.F).norm() <= 1e-12 * w.F.norm());
    }
  const Evaluator ev(std::make_shared<const Surface>(P::ellipsoid(0.03, 0.02, 0.01, 32, 17)), Li3D());
  auto ws2 = ev.make_workspace();
  std::vector<Pose> Xs(37);
  std::vector<Twist> Vs(37);
  for (int i = 0; i < 37; ++i) {
    Xs[i] = at(0.01 * i, 0, -0.004 + 1e-4 * i, yaw(0.1 * i));
    Vs[i] = moving({0.1, 0.01 * i, 0}, {0, 0, 0.1 * i});
  }
  std::vector<Wrench3D> out(37);
  ev.evaluate_batch(Xs.data(), Vs.data(), 37, {}, out.data());
  for (int i = 0; i < 37; ++i) {
    const Wrench3D s = ev.evaluate(Xs[i], Vs[i], {}, ws2);
    CHECK(out[i].F == s.F);
    CHECK(out[i].M == s.M);
  }
}

TEST_CASE("3D: cluster culling and candidate spans change nothing (against the plain per-face sum)",
          "[evaluator][culling]") {
  // The evaluator skips clusters that are dry or face away, takes wholly submerged, wholly
  // leading clusters without a per-element test, and sweeps per-cluster candidate spans.
  // Reference: wrench_jacobian's value, which decides every face on its own with no clusters,
  // with the exact laws. Named tolerances: the hot path's resampling of the table (2049 points)
  // and of Li's speed fractions (1025), as in test_gradient3d.cpp, and summation rounding for
  // the 3D-RFT. Translating bodies (the culling by normal cone applies then), at random
  // rotations and at depths from fully submerged (every cluster wholly submerged) to barely
  // touching; horizontally (every law's motion-frame kernel) and, for the laws of any motion on
  // the ellipsoid and the long-faced bodies, with a vertical part and spinning as well (their
  // general kernel, and when spinning the prefilter's leading test at each centroid; the
  // reference's cost under the sanitiser build keeps the sphere out of these).
  // A generic table: its bilinear grid against the Hermite interpolant, per element within
  // Generic3D::kResampleBound of the table's largest |alpha| (test_medium3d.cpp), and so the sums
  // relative to their size where the elements' stresses are near the largest; measured up to
  // 1.05e-3 (the moment on the ellipsoid barely touching, under the crease interpolant).
  const double tol[4] = {2e-5, 2e-6, 1e-11, Generic3D::kResampleBound};
  const Medium3D media[4] = {PlateTable3D(wedge()), Li3D(), Rft3D(), Generic3D(test::dem_generic())};
  // Also bodies of long faces, whose element radius exceeds their depth (a box of two
  // triangles per side, a rod of 24 strips): classify proves their clusters wholly wet by the
  // clusters' boxes, and the main pass takes them without the band's clipping.
  const TriMesh bodies[4] = {P::sphere(0.02, 100, 51), P::ellipsoid(0.03, 0.02, 0.01, 48, 25),
                             P::box(0.03, 0.02, 0.012, 0.05), P::cylinder(0.0254, 0.1, 24)};
  const double depths[3] = {-0.03, -0.004, 0.008};  // body origin's z; the surface is z = 0
  std::mt19937 rng(11), spin(12), long_faces(13);  // spin, long_faces: streams of their own, so
                                                    // the other cases keep their draws
  std::normal_distribution<double> N;
  for (int m = 0; m < 4; ++m)
    for (const TriMesh& mesh : bodies) {
      const Evaluator ev(std::make_shared<const Surface>(mesh), media[m]);
      auto ws = ev.make_workspace();
      // Spinning, the generic table resampled 4 times finer: its bilinear error falls 16-fold
      // (measured 13-16 times on these states), so the check isolates the spans and the
      // prefilter (the default grid's error reached 3.3e-3 of F on one barely wet state).
      const Evaluator ev_fine(std::make_shared<const Surface>(mesh),
                              m == 3 ? Medium3D(Generic3D(test::dem_generic(), 384)) : media[m]);
      auto ws_fine = ev_fine.make_workspace();
      for (double z : depths)
        for (int motion : {0, 1, 2}) {  // horizontal, climbing, climbing and spinning
          if (motion > 0 && (m == 0 || &mesh == &bodies[0])) continue;  // the table is for horizontal motion
          INFO("law " << m << ", " << mesh.faces.size() << " faces, z = " << z << ", motion " << motion);
          std::mt19937& g = &mesh < &bodies[2] ? rng : long_faces;  // the first bodies keep their draws
          const Matrix3d R = Eigen::Quaterniond(N(g), N(g), N(g), N(g)).normalized().toRotationMatrix();
          const Pose X = at(0.01 * N(g), 0.01 * N(g), z, R);
          const Twist V = moving({0.1 * N(g), 0.1 * N(g), motion > 0 ? 0.03 * N(g) : 0.0},
                                 motion == 2 ? Vector3d(5 * N(spin), 5 * N(spin), 5 * N(spin)) : Vector3d::Zero());
          const Wrench3D w = motion == 2 ? ev_fine.evaluate(X, V, {}, ws_fine) : ev.evaluate(X, V, {}, ws);
          const Wrench3D ref = wrench_jacobian(mesh, ev_fine.medium(), X, V, {}, false).wrench;
          REQUIRE(ref.leading > 0);
          CHECK(w.leading == ref.leading);
          CHECK(w.clipped == ref.clipped);
          CHECK(w.flags == ref.flags);
          CHECK((w.F - ref.F).norm() <= tol[m] * ref.F.norm());
          CHECK((w.M - ref.M).norm() <= tol[m] * ref.M.norm());
        }
    }
}

TEST_CASE("3D: one triangle in every wet configuration against the polygon clip", "[evaluator][clipping]") {
  // A single tilted triangle, its vertex depths set to every sign pattern (0, 1, 2 or 3 wet
  // vertices, and vertices exactly on the surface), each vertex in turn the odd one out. The
  // evaluator's branch-free corner integrals against wrench_jacobian's value, which clips the
  // face as a polygon (Sutherland-Hodgman) and integrates its triangles: an independent
  // method. Tolerances: for the 3D-RFT (the same formulas) rounding of sums of a few products,
  // 1e-12 of the force; for Li the hot path's resampled speed fractions, 2e-6 (as in
  // test_gradient3d.cpp).
  const double levels[3][3] = {{0.004, -0.003, -0.002}, {0.004, 0.003, -0.002}, {0.0, -0.003, 0.002}};
  const Vector3d a(0.00, 0.00, 0.0), b(0.02, 0.005, 0.0), c(0.004, 0.018, 0.0);
  for (const auto& lv : levels)
    for (int rot = 0; rot < 3; ++rot)
      for (double shift : {0.0, 0.01, -0.01}) {
        TriMesh m;
        // vertex k gets depth lv[(k + rot) % 3] + shift: z = -depth
        const Vector3d base[3] = {a, b, c};
        for (int k = 0; k < 3; ++k) {
          Vector3d v = base[k];
          v.z() = -(lv[(k + rot) % 3] + shift);
          m.vertices.push_back(v);
        }
        m.faces.push_back({0, 1, 2});
        // Moving against the face's normal side so that it leads, under each law.
        const Vector3d n = (m.vertices[1] - m.vertices[0]).cross(m.vertices[2] - m.vertices[0]).normalized();
        // Along the normal (the general kernel) and horizontally (the motion-frame kernel).
        const Vector3d nh(n.x(), n.y(), 0.0);  // n . v = |n_h| v > 0: the element leads
        const Medium3D media[2] = {Li3D(), Rft3D()};
        const double tol[2] = {2e-6, 1e-12};
        for (const Twist& V : {moving(0.1 * (n + Vector3d(0.2, 0.1, 0.0)).normalized()), moving(0.1 * nh.normalized())})
          for (int law = 0; law < 2; ++law) {
            const Medium3D& med = media[law];
            INFO("levels " << lv[0] << " " << lv[1] << " " << lv[2] << ", rot " << rot << ", shift " << shift
                           << ", law " << law << ", v_z " << V.v_WB.z());
            SurfaceOptions open;  // one triangle: an open surface, accepted and flagged
            open.allow_open = true;
            const Wrench3D w = run(m, med, Pose{}, V, {}, open);
            const Wrench3D ref = wrench_jacobian(m, med, Pose{}, V, {}, false).wrench;
            CHECK(w.flags == (ref.flags | kOpenSurface));
            CHECK(w.leading == ref.leading);
            CHECK(w.clipped == ref.clipped);
            const double scale = std::max(ref.F.norm(), 1e-300);
            CHECK((w.F - ref.F).norm() <= tol[law] * scale);
            CHECK((w.M - ref.M).norm() <= tol[law] * std::max(ref.M.norm(), 1e-300));
          }
      }
}

TEST_CASE("3D: the 3D-RFT is continuous where a leading face's n . r changes sign (issue 17)",
          "[evaluator][continuity]") {
  // The reproduction: a box rolled by -36.87 deg (atan 3/4) about x, moving 45 degrees
  // down: two faces' normals, (0, +-0.8, -0.6), have n . r = 0 at yaw 0, and a yaw of
  // +-1e-4 deg moves them to either side. The law is continuous there, so F changes by
  // O(yaw): 1e-4 deg is 1.7e-6 rad, and 1e-4 of |F| bounds it generously. (With psi by atan2
  // F moved from (-2.708, 0.695, 6.520) to (-3.334, 2.961, 7.774) N.)
  const TriMesh m = P::box(0.02, 0.03, 0.01, 0.0025);
  auto pose = [](double yaw_deg) {
    return at(0, 0, -0.05,
              (Eigen::AngleAxisd(deg2rad(yaw_deg), Vector3d::UnitZ()) *
               Eigen::AngleAxisd(deg2rad(-36.869898), Vector3d::UnitX()))
                  .toRotationMatrix());
  };
  const Wrench3D a = run(m, Rft3D(), pose(-1e-4), moving({0.1, 0, -0.1}));
  const Wrench3D b = run(m, Rft3D(), pose(1e-4), moving({0.1, 0, -0.1}));
  INFO("F(-1e-4 deg) " << a.F.transpose() << ", F(+1e-4 deg) " << b.F.transpose());
  REQUIRE(a.F.norm() > 1.0);
  CHECK((a.F - b.F).norm() <= 1e-4 * a.F.norm());
  CHECK((a.M - b.M).norm() <= 1e-4 * a.F.norm() * 0.03);
}

TEST_CASE("3D: the plate table out of the horizontal gives a zero, flagged force (issue 17)",
          "[evaluator][table][outside]") {
  // A flat-bottomed foot (a box) pressed straight down, and with a horizontal speed of 1e-6
  // m/s: both are outside the table (|v_z| / |v| > kHorizontalTolerance). Before, the first
  // got the table's alpha = 0 row times area times depth, the second the full horizontal drag.
  const TriMesh foot = P::box(0.04, 0.04, 0.01, 0.005);
  const Evaluator ev(std::make_shared<const Surface>(foot), PlateTable3D(test::dem_table()));
  auto ws = ev.make_workspace(true);
  const Pose X = at(0, 0, -0.03);
  for (const Vector3d& v : {Vector3d(0, 0, -0.1), Vector3d(1e-6, 0, -0.1), Vector3d(0.1, 0, -0.0011)}) {
    INFO("v " << v.transpose());
    const Wrench3D w = ev.evaluate(X, moving(v), {}, ws);
    CHECK((w.flags & kOutsideModel));
    CHECK(w.outside_model > 0);
    CHECK(w.outside_model == w.leading);  // every leading element is outside
    CHECK(w.F.norm() == 0.0);
    CHECK(w.M.norm() == 0.0);
    double stored = 0.0;
    for (std::size_t i = 0; i < ws.fx().size(); ++i) stored += std::abs(ws.fx()[i]) + std::abs(ws.fz()[i]);
    CHECK(stored == 0.0);
    // The Jacobian's wrench says the same.
    const WrenchJacobian3D J = wrench_jacobian(foot, PlateTable3D(test::dem_table()), X, moving(v), {});
    CHECK((J.wrench.flags & kOutsideModel));
    CHECK(J.wrench.F.norm() == 0.0);
    CHECK(J.position.norm() == 0.0);
  }
  // Within the tolerance (|v_z| / |v| = 0.9e-2) the motion is horizontal: a sphere feels the
  // drag of its horizontal motion, unflagged, and its leading half tilts by 0.009 rad, which
  // moves the force by about that fraction (bounded here by 3%). (A flat bottom would start
  // to lead: the strict rule's jump, not this tolerance.)
  const Evaluator es(std::make_shared<const Surface>(P::sphere(0.02, 48, 25)), PlateTable3D(test::dem_table()));
  auto wss = es.make_workspace();
  const Wrench3D h0 = es.evaluate(X, moving({0.1, 0, 0}), {}, wss);
  const Wrench3D h1 = es.evaluate(X, moving({0.1, 0, -0.0009}), {}, wss);
  CHECK_FALSE((h1.flags & kOutsideModel));
  CHECK(h1.outside_model == 0);
  CHECK(h0.F.x() < 0.0);
  CHECK((h1.F - h0.F).norm() <= 0.03 * h0.F.norm());
  // A rotating body (the general kernel) decides per element: a wheel-like spin about y at the
  // surface gives every bottom element a vertical part; with no rotation the drag is whole.
  const Wrench3D r = ev.evaluate(X, moving({0.1, 0, 0}, {0, 20, 0}), {}, ws);
  CHECK((r.flags & kOutsideModel));
  CHECK(r.outside_model > 0);
  CHECK(r.outside_model <= r.leading);
}

TEST_CASE("3D: the face order of a mesh changes neither the wrench nor the per-element output (issue 17)",
          "[evaluator][order]") {
  // The Surface clusters its elements by geometry whatever the input order; per-element
  // outputs stay indexed by input face. A shuffled sphere against the generated one, three
  // laws, half submerged and crossing the surface: the wrench to summation rounding, each
  // element's force to rounding of its own (main and band passes give a submerged element the
  // same integral: 1e-12 of the largest element force).
  const TriMesh m = P::sphere(0.02, 40, 21);
  TriMesh shuffled = m;
  std::vector<std::size_t> perm(m.faces.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
  std::mt19937 g(3);
  std::shuffle(perm.begin(), perm.end(), g);
  for (std::size_t k = 0; k < perm.size(); ++k) shuffled.faces[k] = m.faces[perm[k]];
  const Surface S(m);
  REQUIRE(S.dropped_faces() == 0);
  for (const Medium3D& med : {Medium3D(PlateTable3D(wedge())), Medium3D(Li3D()), Medium3D(Rft3D()),
                              Medium3D(Generic3D(test::dem_generic()))}) {
    const Evaluator a(std::make_shared<const Surface>(m), med), b(std::make_shared<const Surface>(shuffled), med);
    auto wa = a.make_workspace(true), wb = b.make_workspace(true);
    for (const double z : {0.0, -0.011}) {
      const Wrench3D A = a.evaluate(at(0, 0, z), moving({0.1, 0.03, 0}), {}, wa);
      const Wrench3D B = b.evaluate(at(0, 0, z), moving({0.1, 0.03, 0}), {}, wb);
      REQUIRE(A.F.norm() > 0.0);
      CHECK((A.F - B.F).norm() <= 1e-12 * A.F.norm());
      CHECK((A.M - B.M).norm() <= 1e-12 * A.F.norm() * 0.02);
      CHECK(A.leading == B.leading);
      double big = 0.0, worst = 0.0;
      for (std::size_t k = 0; k < perm.size(); ++k) {
        big = std::max(big, std::abs(wa.fx()[perm[k]]) + std::abs(wa.fz()[perm[k]]));
        worst = std::max({worst, std::abs(wb.fx()[k] - wa.fx()[perm[k]]), std::abs(wb.fy()[k] - wa.fy()[perm[k]]),
                          std::abs(wb.fz()[k] - wa.fz()[perm[k]])});
      }
      CHECK(worst <= 1e-12 * big);
    }
  }
}

TEST_CASE("3D: a leading ramp makes the force continuous where n . v crosses 0 (issue 17)",
          "[evaluator][ramp]") {
  // The foot: a flat sole dragged with v_z = 0 and v_z = -1e-8 m/s. Under the strict
  // rule (Li, the table) the sole starts to lead and the force jumps (documented, the
  // default); with a ramp of width 0.05 the sole's weight is 1e-7 / 0.05 = 2e-6 and the
  // force moves by that order (bounded here by 1e-4 of |F|).
  const TriMesh foot = P::box(0.04, 0.04, 0.01, 0.005);
  const Pose X = at(0, 0, -0.03);
  EvalOptions ramp;
  ramp.lead_ramp = 0.05;
  for (const Medium3D& med : {Medium3D(Li3D()), Medium3D(PlateTable3D(test::dem_table())), Medium3D(Rft3D()),
                              Medium3D(Generic3D(test::dem_generic()))}) {
    const Evaluator ev(std::make_shared<const Surface>(foot), med);
    auto ws = ev.make_workspace();
    const Wrench3D a = ev.evaluate(X, moving({0.1, 0, 0}), ramp, ws);
    const Wrench3D b = ev.evaluate(X, moving({0.1, 0, -1e-8}), ramp, ws);
    // and rising by 1e-8 (the 3D-RFT's inclusive rule: the top face stops leading)
    const Wrench3D c = ev.evaluate(X, moving({0.1, 0, 1e-8}), ramp, ws);
    REQUIRE(a.F.norm() > 0.1);
    CHECK((a.F - b.F).norm() <= 1e-4 * a.F.norm());
    CHECK((a.F - c.F).norm() <= 1e-4 * a.F.norm());
    // Without the ramp, each law's own rule, and its jump.
    const Wrench3D r0 = ev.evaluate(X, moving({0.1, 0, 0}), {}, ws);
    const Wrench3D rd = ev.evaluate(X, moving({0.1, 0, -1e-8}), {}, ws);
    const Wrench3D ru = ev.evaluate(X, moving({0.1, 0, 1e-8}), {}, ws);
    const bool inclusive = std::holds_alternative<Rft3D>(med);
    CHECK((r0.F - (inclusive ? ru.F : rd.F)).norm() > 0.1 * r0.F.norm());
    // Horizontal drag of a box: every face has n . v_hat = 1, 0 or -1, where the ramp equals
    // the rule (strict: weight 0 at 0; inclusive: 1 at 0).
    CHECK((a.F - r0.F).norm() <= 1e-12 * r0.F.norm());
  }
  // Out-of-range ramps are flagged with a zero wrench, never thrown.
  const Evaluator ev(std::make_shared<const Surface>(foot), Li3D());
  auto ws = ev.make_workspace();
  for (const double w : {-0.1, 1.0, std::nan("")}) {
    EvalOptions bad;
    bad.lead_ramp = w;
    const Wrench3D r = ev.evaluate(X, moving({0.1, 0, 0}), bad, ws);
    CHECK((r.flags & (kBadOption | kNonFiniteInput)));
    CHECK(r.F.norm() == 0.0);
  }
}

TEST_CASE("3D: an underside weight scales the faces looking down, against the sphere quadrature (issue 20)",
          "[evaluator][underside]") {
  // Faces with n_z < 0 carry w of their force (EvalOptions::underside_weight). Reference:
  // reference_sphere_force with the same weight, whose integrals split at n_z = 0; the UV
  // sphere's equator is a ring of vertices, so no face straddles the step and the mesh sum keeps
  // its second-order error (the convergence case above: below 2e-3 at 128 segments).
  const double R = 0.02, d = 0.04, w = 0.9;
  const TriMesh m = P::sphere(R, 128, 65);
  // (Quadrature to 1e-7: far below the 2e-3 compared against, and a tenth of the time.)
  Quadrature3DOptions q, q1;
  q.rel_tol = q1.rel_tol = 1e-7;
  q.underside_weight = w;
  q1.underside_weight = 1.0;
  EvalOptions o, o1;
  o.underside_weight = w;
  o1.underside_weight = 1.0;  // the plain sum (the generic table's own default is 0.85)
  for (const Medium3D& med : {Medium3D(Li3D()), Medium3D(Generic3D(test::dem_generic()))}) {
    const bool li = std::holds_alternative<Li3D>(med);
    INFO((li ? "li2013" : "generic"));
    if (li) {  // (the generic table's quadrature, with its grid's kinks, costs ten times more: Li's covers the kernel)
      const Vector3d ref = reference_sphere_force(med, R, d, {0.1, 0, 0}, q);
      const Vector3d plain = reference_sphere_force(med, R, d, {0.1, 0, 0}, q1);
      const Wrench3D a = run(m, med, at(0, 0, -d), moving({0.1, 0, 0}), o);
      CHECK((a.F - ref).norm() < 2e-3 * ref.norm());
      CHECK((ref - plain).norm() > 0.02 * plain.norm());  // well above that tolerance
    }
    // Pressed down, every leading face looks down: exactly w times the plain sum; pulled up,
    // none does: the plain sum.
    const Wrench3D dn = run(m, med, at(0, 0, -d), moving({0, 0, -0.1}), o),
                   dn1 = run(m, med, at(0, 0, -d), moving({0, 0, -0.1}), o1);
    const Wrench3D up = run(m, med, at(0, 0, -d), moving({0, 0, 0.1}), o),
                   up1 = run(m, med, at(0, 0, -d), moving({0, 0, 0.1}), o1);
    CHECK((dn.F - w * dn1.F).norm() <= 1e-12 * dn1.F.norm());
    CHECK((dn.M - w * dn1.M).norm() <= 1e-12 * dn1.F.norm() * R);
    CHECK((up.F - up1.F).norm() <= 1e-12 * up1.F.norm());
  }
  // The plate table's motion-frame kernel and the general (turning) kernel apply it too.
  const Medium3D table = PlateTable3D(test::dem_table());
  const Wrench3D t = run(m, table, at(0, 0, -d), moving({0.1, 0, 0}), o);
  const Vector3d tref = reference_sphere_force(table, R, d, {0.1, 0, 0}, q);
  CHECK((tref - reference_sphere_force(table, R, d, {0.1, 0, 0}, q1)).norm() > 0.02 * tref.norm());
  CHECK((t.F - tref).norm() < 2e-3 * tref.norm());
  const Wrench3D spin = run(m, table, at(0, 0, -d), moving({0.1, 0, 0}, {0, 0, 1e-9}), o);
  CHECK((spin.F - t.F).norm() <= 1e-6 * t.F.norm());
  // Weights outside (0, 1] are flagged with a zero wrench, never thrown.
  for (const double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    EvalOptions b;
    b.underside_weight = bad;
    const Wrench3D r = run(m, Li3D(), at(0, 0, -d), moving({0.1, 0, 0}), b);
    CHECK((r.flags & (std::isnan(bad) ? kNonFiniteInput : kBadOption)));
    CHECK(r.F.norm() == 0.0);
  }
  Quadrature3DOptions bq;
  bq.underside_weight = 0.0;
  CHECK_THROWS_AS(reference_sphere_force(Li3D(), R, d, {0.1, 0, 0}, bq), InputError);
}

TEST_CASE("3D: with no underside weight given, each law takes its own default (issue 20)", "[evaluator][underside]") {
  // EvalOptions::underside_weight unset: default_underside_weight(medium), 0.85 for a DEM generic
  // table's whole plate (the model-error benchmark's per-law choice), 1 for the others. Reference:
  // the same call with that weight given (one code path: bit-identical), and pressed straight
  // down, where every leading face looks down, 0.85 times the plain sum given as weight 1. The
  // Jacobian's value and the sphere quadrature resolve the same default.
  const double R = 0.02, d = 0.04;
  const TriMesh m = P::sphere(R, 48, 25);
  const Medium3D dem = Generic3D(test::dem_generic());
  for (const Medium3D& med : {dem, Medium3D(Li3D()), Medium3D(PlateTable3D(test::dem_table())), Medium3D(Rft3D())}) {
    INFO(med.index());
    EvalOptions given;
    given.underside_weight = default_underside_weight(med);
    for (const Vector3d& v : {Vector3d(0.1, 0, 0), Vector3d(0.1, 0.02, -0.05)}) {
      if (std::holds_alternative<PlateTable3D>(med) && v.z() != 0.0) continue;  // horizontal drag only
      const Wrench3D a = run(m, med, at(0, 0, -d), moving(v, {0, 0.5, 0})),
                     b = run(m, med, at(0, 0, -d), moving(v, {0, 0.5, 0}), given);
      CHECK(a.F == b.F);
      CHECK(a.M == b.M);
    }
  }
  EvalOptions plain;
  plain.underside_weight = 1.0;
  const double w = kDemWholeUndersideWeight;
  const Wrench3D dn = run(m, dem, at(0, 0, -d), moving({0, 0, -0.1})),
                 dn1 = run(m, dem, at(0, 0, -d), moving({0, 0, -0.1}), plain);
  CHECK((dn.F - w * dn1.F).norm() <= 1e-12 * dn1.F.norm());
  // The Jacobian (its value from the exact table, not the evaluator's grid): pressed down, 0.85
  // of its own plain sum.
  const Pose X = at(0, 0, -d);
  const WrenchJacobian3D J = wrench_jacobian(m, dem, X, moving({0, 0, -0.1}), EvalOptions{}, false);
  const WrenchJacobian3D J1 = wrench_jacobian(m, dem, X, moving({0, 0, -0.1}), plain, false);
  CHECK((J.wrench.F - w * J1.wrench.F).norm() <= 1e-12 * J1.wrench.F.norm());
  CHECK((J.velocity - w * J1.velocity).norm() <= 1e-12 * J1.velocity.norm());
  // The sphere quadrature (horizontal drag): the default is the weight 0.85 given, not the plain sum.
  Quadrature3DOptions q, q85, q1;
  q.rel_tol = q85.rel_tol = q1.rel_tol = 1e-6;
  q85.underside_weight = w;
  q1.underside_weight = 1.0;
  const Vector3d r = reference_sphere_force(dem, R, d, {0.1, 0, 0}, q),
                 r85 = reference_sphere_force(dem, R, d, {0.1, 0, 0}, q85);
  CHECK(r == r85);
  CHECK((r - reference_sphere_force(dem, R, d, {0.1, 0, 0}, q1)).norm() > 0.02 * r.norm());
}
