// Mesh intruders: the closest-feature resolution on closed forms (a box's faces, edges and
// corners; a sphere), the refusals, containment, and the independent reference of a prism built
// both ways: a square section through the periodic slab and the same prism as a mesh must give
// the same contact forces to rounding on the same grains.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dem_fixtures.hpp"
#include "grft/dem/intrusion.hpp"
#include "grft/dem/world.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"
#include "grft/body/trimesh.hpp"

using namespace grft::dem;
using grft::CrossSection;
using grft::TriMesh;
namespace prim = grft::primitives;

namespace {
// Closest points on flat faces and straight edges are exact to a few ulps of the 1e-2 m scale.
constexpr double kGeomTol = 1e-12;
}  // namespace

TEST_CASE("dem mesh intruder: a box's faces, edges and corners each give one contact", "[dem]") {
  // A 2 cm cube split into 5 mm cells (flat internal edges between coplanar faces).
  const MeshIntruder box(prim::box(0.02, 0.02, 0.02, 0.005), "box");
  const double r = 1.5e-3;
  MeshContact c[kMaxGrainContacts];
  SECTION("over a face, above an internal edge and a face centre") {
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0021, 0.0033, 0.011), Eigen::Vector3d(0.0, 0.0, 0.011),
                                    Eigen::Vector3d(0.0025, 0.0025, 0.011)}) {
      INFO(p.transpose());
      REQUIRE(box.contacts(p, r, c) == 1);
      CHECK(c[0].distance == Approx(1e-3).epsilon(kGeomTol));
      CHECK(c[0].normal.z() == Approx(1.0).epsilon(kGeomTol));
    }
  }
  SECTION("beyond an edge: one contact from the edge") {
    const Eigen::Vector3d p(0.0106, 0.004, 0.0108);  // beyond the edge x = z = 0.01
    REQUIRE(box.contacts(p, r, c) == 1);
    CHECK(c[0].distance == Approx(1e-3).epsilon(kGeomTol));
    CHECK((c[0].point - Eigen::Vector3d(0.01, 0.004, 0.01)).norm() < kGeomTol);
  }
  SECTION("beyond a corner: one contact from the vertex") {
    const Eigen::Vector3d p = Eigen::Vector3d::Constant(0.01) + Eigen::Vector3d::Constant(1e-3 / std::sqrt(3.0));
    REQUIRE(box.contacts(p, r, c) == 1);
    CHECK(c[0].distance == Approx(1e-3).epsilon(kGeomTol));
    CHECK((c[0].point - Eigen::Vector3d::Constant(0.01)).norm() < kGeomTol);
  }
  SECTION("inside, far away: none; containment") {
    CHECK(box.contacts({0.0, 0.0, 0.0}, r, c) == 0);
    CHECK(box.contacts({0.05, 0.0, 0.0}, r, c) == 0);
    CHECK(box.contains({0.009, -0.009, 0.009}));
    CHECK_FALSE(box.contains({0.011, 0.0, 0.0}));
    CHECK(box.inside_near_surface({0.0095, 0.0, 0.0}, r));
    CHECK_FALSE(box.inside_near_surface({0.0105, 0.0, 0.0}, r));
    CHECK(box.inside_near_surface({0.0099, 0.0099, 0.0099}, r));  // near a corner, inside
    CHECK_FALSE(box.inside_near_surface({0.0101, 0.0101, 0.0101}, r));
  }
}

TEST_CASE("dem mesh intruder: a faceted sphere gives one contact at the sphere's distance", "[dem]") {
  // A UV sphere of radius 1 cm (64 x 32): a grain 1 mm off the surface anywhere touches it once,
  // at 1 mm up to the facets' sagitta (R (1 - cos(pi / 32)) = 48 um), with a radial normal.
  const double R = 0.01, r = 1.5e-3;
  const MeshIntruder s(prim::sphere(R, 64, 32), "sphere");
  std::mt19937 rng(5);
  std::normal_distribution<double> N;
  const double sagitta = R * (1 - std::cos(3.14159265358979323846 / 32));
  MeshContact c[kMaxGrainContacts];
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d u = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
    const Eigen::Vector3d p = (R + 1e-3) * u;
    REQUIRE(s.contacts(p, r, c) == 1);
    CHECK(c[0].distance == Approx(1e-3).margin(sagitta));
    CHECK(c[0].normal.dot(u) > std::cos(3.14159265358979323846 / 16));
    CHECK(s.contains(0.9 * R * u));
    CHECK_FALSE(s.contains(1.1 * R * u));
  }
}

TEST_CASE("dem mesh intruder: open, inconsistent and inward meshes are refused by edge", "[dem]") {
  TriMesh m = prim::box(0.02, 0.02, 0.02, 0.01);
  TriMesh open = m;
  open.faces.pop_back();
  CHECK_THROWS_WITH(MeshIntruder(open), Catch::Contains("in 1 face(s)"));
  TriMesh flipped = m;
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  CHECK_THROWS_WITH(MeshIntruder(flipped), Catch::Contains("not consistently wound"));
  TriMesh inward = m;
  for (auto& f : inward.faces) std::swap(f[1], f[2]);
  CHECK_THROWS_WITH(MeshIntruder(inward), Catch::Contains("negative volume"));
}

TEST_CASE("dem mesh intruder: a prism built as a section and as a mesh gives the same forces", "[dem]") {
  // The shared small bed with a 2.5 PD square rod through the slab at 4 PD depth, moving and
  // turning: every grain's force and torque and the intruder's load agree to rounding between
  // the section intruder and the mesh of the same prism (extruded over the period, centred on it).
  const grft::test::SmallBed& bed = grft::test::small_bed();
  const double side = 2.5 * kPD, ly = bed.world->box().ly;
  const Eigen::Vector2d at(0.5 * bed.world->box().lx, bed.report.surface_z - 4 * kPD);
  World a = copy_world(*bed.world);
  // Grains are cleared from a smaller rod (85%), so the rod overlaps a few of its neighbours.
  Intruder smaller(CrossSection::square(0.85 * side));
  smaller.position = at;
  smaller.angle = 0.3;
  remove_overlapping(a.grains_mut(), smaller);
  auto sec = std::make_unique<Intruder>(CrossSection::square(side));
  sec->position = at;
  sec->velocity = {0.1, -0.03};
  sec->omega = 4.0;
  sec->angle = 0.3;
  World b = copy_world(a);
  a.set_intruder(std::move(sec));
  auto mesh = std::make_unique<MeshIntruder>(prim::extrude(CrossSection::square(side), ly, 4), "square prism");
  mesh->position = {at.x(), 0.5 * ly, at.y()};
  // The section's angle about +y as a rotation matrix (intruder.hpp's sense).
  const double ca = std::cos(0.3), sa = std::sin(0.3);
  mesh->rotation << ca, 0, sa, 0, 1, 0, -sa, 0, ca;
  mesh->velocity = {0.1, 0.0, -0.03};
  mesh->omega = {0.0, 4.0, 0.0};
  b.set_mesh_intruder(std::move(mesh));
  const auto fa = a.forces_now(false), fb = b.forces_now(false);
  REQUIRE(a.load().lead.norm() > 0.0);  // the rod is in contact
  double scale = 0;
  for (double v : fa[2]) scale = std::max(scale, std::abs(v));
  for (int c = 0; c < 6; ++c)
    for (std::size_t i = 0; i < fa[c].size(); ++i) REQUIRE(fb[c][i] == Approx(fa[c][i]).margin(1e-9 * scale));
  CHECK(b.load().force3.x() == Approx(a.load().total().x()).epsilon(1e-9));
  CHECK(b.load().force3.z() == Approx(a.load().total().y()).epsilon(1e-9));
  CHECK(b.load().torque3.y() == Approx(a.load().torque).epsilon(1e-9));
}

TEST_CASE("dem world: walls in y bounce a grain with the law's wall restitution", "[dem]") {
  // A grain thrown at the wall y = 0 of a box with walls in y: it comes back at the restitution
  // of the grain-wall collision the DEM's own step gives (collide_verlet, m_eff = m), and the
  // wall's push is reported in wall_force3.
  Grains g;
  const double d = 3e-3, v = 0.3;
  g.add(0.05, 0.004, 0.02, 0.5 * d, GrainSpec{}.mass(d));
  g.vy[0] = -v;
  World w(Box{0.1, 0.012, false}, GrainSpec{}, ContactLaw{}, Numerics{}, std::move(g));
  w.set_gravity(0.0);  // the collision alone
  const CollisionResult ref = collide_verlet(ContactLaw{}, GrainSpec{}.mass(d), v, w.dt());
  double push = 0;
  for (int k = 0; k < 20000 && w.grains().vy[0] <= 0.0; ++k) {
    w.step(1);
    push = std::max(push, w.wall_force3().y());
  }
  for (int k = 0; k < 2000; ++k) w.step(1);  // well clear of the wall
  // The reference starts its collision at contact; the run's contact begins at some phase of a
  // step, which moves e by up to about (1 / dt_safety)^2 = 6e-4.
  CHECK(w.grains().vy[0] / v == Approx(ref.restitution).margin(1e-3));
  CHECK(push > 0.0);
}

namespace {
using Bed3 = grft::test::SmallBed;
const Bed3& bed3() { return grft::test::small_bed3(); }
}  // namespace

TEST_CASE("dem mesh intrusion: 3D momentum balance of grains, walls, gravity and a turning sphere", "[dem]") {
  // As in the slab (test_intrusion.cpp), now with walls in y and a mesh: P_{n+1} - P_n =
  // dt/2 (F_n + F_{n+1}) in x, y and z, to rounding (1e-9 of the impulse scale).
  const Bed3& b = bed3();
  World w = copy_world(*b.world);
  auto s = std::make_unique<MeshIntruder>(prim::sphere(1.5 * kPD, 24, 12), "sphere");
  s->position = {0.5 * w.box().lx, 0.5 * w.box().ly, b.report.surface_z - 3 * kPD};
  s->velocity = {0.1, 0.02, -0.02};
  s->omega = {3.0, 5.0, -2.0};
  {
    Grains& g = w.grains_mut();
    std::vector<char> rm(g.size(), 0);
    MeshContact mc[kMaxGrainContacts];
    for (std::size_t i = 0; i < g.size(); ++i) {
      const Eigen::Vector3d p = s->to_body({g.x[i], g.y[i], g.z[i]});
      rm[i] = s->contains(p) || s->contacts(p, g.r[i], mc) > 0;
    }
    g.erase_if(rm);
  }
  w.set_mesh_intruder(std::move(s));
  double mass = 0;
  for (double m : w.grains().m) mass += m;
  auto external = [&] {
    return Eigen::Vector3d(w.wall_force3() - w.load().force3 - Eigen::Vector3d(0.0, 0.0, mass * w.gravity()));
  };
  w.step(0);
  const Eigen::Vector3d p0 = w.momentum();
  Eigen::Vector3d f_prev = external(), impulse = Eigen::Vector3d::Zero(), scale = Eigen::Vector3d::Zero();
  for (int k = 0; k < 2000; ++k) {
    w.step(1);
    const Eigen::Vector3d f = external();
    impulse += 0.5 * w.dt() * (f_prev + f);
    scale += w.dt() * (f.cwiseAbs() + Eigen::Vector3d(0.0, 0.0, mass * w.gravity()));
    f_prev = f;
  }
  const Eigen::Vector3d dp = w.momentum() - p0;
  for (int c = 0; c < 3; ++c) {
    INFO("component " << c << ": dP " << dp[c] << ", impulse " << impulse[c]);
    CHECK(std::abs(dp[c] - impulse[c]) < 1e-9 * scale[c]);
  }
  CHECK(w.load().force3.norm() > 0.0);
}

TEST_CASE("dem mesh intrusion: grains centred on the body's surface at insertion are removed", "[dem]") {
  // A 1 cm tetrahedron (corner at its origin, edges along x, y and z) placed with grains whose
  // centres lie exactly on it: on its z edge, on its corner, and in its slanted face; and one a
  // radius and a bit off the x-y face (kept). The first three have no contact normal (distance
  // 0), and a grain left there meets the body at full overlap, half a small diameter, once the
  // body has moved (before: this drag stopped at its first step on the overlap check).
  // The body then moves 1 mm along +x without a failed check.
  const double r = 1.5e-3, e = 0.01;
  const Eigen::Vector3d c(0.05, 0.03, 0.03);  // the body origin at the start
  TriMesh tet;
  tet.vertices = {{0, 0, 0}, {e, 0, 0}, {0, e, 0}, {0, 0, e}};
  tet.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  Grains g;
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.0, 0.0, 0.0049), Eigen::Vector3d(0.0, 0.0, 0.0),
                                   Eigen::Vector3d(e / 3, e / 3, e / 3), Eigen::Vector3d(0.004, 0.004, -r - 1e-4)})
    g.add(c.x() + q.x(), c.y() + q.y(), c.z() + q.z(), r, GrainSpec{}.mass(2 * r));
  World w(Box{0.1, 0.06, false}, GrainSpec{}, ContactLaw{}, Numerics{}, std::move(g));
  w.set_gravity(0.0);
  MeshIntrusionConfig mc;
  mc.start_x = c.x();
  mc.start_y = c.y();
  mc.depth = -c.z();  // the origin at height c.z above a "surface" at 0
  mc.motion = {{{0.05, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.02}};
  mc.wall_margin = 0.0;
  IntrusionResult res;
  REQUIRE_NOTHROW(res = intrude_mesh(w, 0.0, tet, "tetrahedron", mc));
  CHECK(res.removed == 3);
  CHECK(res.grains == 1);
  CHECK(res.max_overlap < 0.02);
  // The distance itself: 0 on the surface, reach beyond it.
  const MeshIntruder body(tet);
  CHECK(body.surface_distance({0.0, 0.0, 0.0049}, r) == 0.0);
  CHECK(body.surface_distance({0.0, 0.0, -0.002}, r) == r);
  CHECK(body.surface_distance({0.004, 0.004, -0.001}, r) == Approx(0.001).epsilon(1e-12));
}

namespace {
// The small 3D bed's drag: 3 PD deep from 0.35 of its length at 0.1 m/s, over `travel_pd` in
// `samples` samples.
MeshIntrusionConfig small_drag3(const Bed3& b, double travel_pd, int samples) {
  MeshIntrusionConfig c;
  c.depth = 3 * kPD;
  c.start_x = 0.35 * b.world->box().lx;
  c.motion = {{{0.1, 0.0, 0.0}, {0.0, 0.0, 0.0}, travel_pd * kPD / 0.1}};
  c.sample_steps = std::lround(c.motion[0].duration / b.world->dt() / samples);
  return c;
}
}  // namespace

TEST_CASE("dem mesh intrusion: a sphere dragged through a 3D bed", "[dem]") {
  // A 3 PD sphere (16 x 8 facets) dragged 0.6 PD at 3 PD depth at 0.1 m/s in 25 samples: the
  // grains take power from it
  // (F.v < 0 by 3 standard errors) and, the scene being mirror-symmetric in y, the side force
  // is zero within 3 standard errors; a periodic bed and a sphere too close to a wall are refused.
  const Bed3& b = bed3();
  const MeshIntrusionConfig c = small_drag3(b, 0.6, 25);
  const TriMesh sphere = prim::sphere(1.5 * kPD, 16, 8);
  const IntrusionResult r = intrude_mesh(*b.world, b.report.surface_z, sphere, "sphere", c);
  REQUIRE(r.segments.size() == 1);
  const SegmentSummary& s = r.segments[0];
  REQUIRE(s.has_stats);
  INFO("F = (" << s.fx.mean << " +- " << s.fx.stderr_ << ", " << s.fy.mean << " +- " << s.fy.stderr_ << ", "
               << s.fz.mean << " +- " << s.fz.stderr_ << ") N");
  CHECK(s.fx.mean < -3 * s.fx.stderr_);
  CHECK(std::abs(s.fy.mean) < 3 * s.fy.stderr_ + 0.05 * std::abs(s.fx.mean));
  CHECK(r.removed > 0);
  MeshIntrusionConfig near = c;
  near.start_y = 0.5 * kPD;
  CHECK_THROWS_WITH(intrude_mesh(*b.world, b.report.surface_z, sphere, "sphere", near), Catch::Contains("wall"));
  const grft::test::SmallBed& slab = grft::test::small_bed();
  CHECK_THROWS_WITH(intrude_mesh(*slab.world, slab.report.surface_z, sphere, "sphere", c), Catch::Contains("periodic"));
}

TEST_CASE("dem mesh intrusion: a dragged sphere's faces add up to its force in every sample", "[dem]") {
  // The per-face record (surface_elements.hpp) of the sphere dragged above: the faces' forces are
  // the body's contacts summed on the face of each contact point, so they add up to the body's
  // force in every sample (the same sums in another order: rounding), and the front half (faces
  // facing +x) carries the drag.
  const Bed3& b = bed3();
  MeshIntrusionConfig c = small_drag3(b, 0.4, 20);
  c.record_elements = true;
  const TriMesh sphere = prim::sphere(1.5 * kPD, 16, 8);
  const IntrusionResult r = intrude_mesh(*b.world, b.report.surface_z, sphere, "sphere", c);
  const SurfaceElements& el = r.elements;
  REQUIRE(el.size() == sphere.faces.size());
  REQUIRE(el.samples() == r.time.size());
  double scale = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k)
    scale = std::max(scale, Eigen::Vector3d(r.lead_fx[k], r.fy[k], r.lead_fz[k]).norm());
  REQUIRE(scale > 0.0);
  constexpr double kSumTol = 1e-10;  // relative to the largest per-sample force
  Eigen::Vector3d front = Eigen::Vector3d::Zero(), back = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < el.samples(); ++k) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t e = 0; e < el.size(); ++e) {
      sum += el.force_at(k, e);
      (el.normal[e].x() > 0 ? front : back) += el.force_at(k, e);
    }
    INFO("sample " << k);
    CHECK((sum - Eigen::Vector3d(r.lead_fx[k], r.fy[k], r.lead_fz[k])).norm() < kSumTol * scale);
  }
  INFO("front half " << front.transpose() << " N, back half " << back.transpose() << " N (sums over samples)");
  CHECK(front.x() < 0.0);
  CHECK(std::abs(back.x()) < std::abs(front.x()));
  // Area and normals from the faces themselves: the faceted sphere's area, outward normals.
  double area = 0;
  for (std::size_t e = 0; e < el.size(); ++e) {
    area += el.area[e];
    CHECK(el.normal[e].dot(el.centroid[e]) > 0.0);
  }
  CHECK(area == Approx(sphere.area()).epsilon(1e-12));
}
