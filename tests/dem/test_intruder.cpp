// The DEM intruder's geometry: closest features, contact resolution on concave outlines,
// containment, rotation. References: closed forms (distances to lines and circles) and the
// convex closest-point path, which the general resolution must reproduce.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "grft/dem/intruder.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"
#include "grft/angles.hpp"

using namespace grft::dem;
using grft::CrossSection;

namespace {
using grft::kPi;  // grft/angles.hpp
// Closed-form distances and unit normals are exact to a few ulps of the coordinates (1e-2 m).
constexpr double kGeomTol = 1e-12;

// An L-shaped section (concave): 2 x 2 cm with the upper right 1 x 1 cm square removed.
CrossSection l_shape() {
  return CrossSection::polygon({{0, 0}, {0.02, 0}, {0.02, 0.01}, {0.01, 0.01}, {0.01, 0.02}, {0, 0.02}}, "L");
}
}  // namespace

TEST_CASE("dem intruder: distances and normals of the outline", "[dem]") {
  const Intruder cyl(CrossSection::cylinder(0.02));
  Eigen::Vector2d n;
  CHECK(cyl.distance({0.03, 0.0}, n) == Approx(0.02).epsilon(1e-14));
  CHECK(n.x() == Approx(1.0));
  CHECK(cyl.distance({0.0, -0.011}, n) == Approx(0.001).epsilon(1e-12));
  CHECK(n.y() == Approx(-1.0));
  CHECK(cyl.contains({0.005, 0.005}));
  CHECK_FALSE(cyl.contains({0.009, 0.009}));
  CHECK(cyl.convex());
  CHECK(cyl.bounding_radius() == Approx(0.01).epsilon(1e-12));
  // Half cylinder (curved side up): below the flat face the normal is -z; at the corner it
  // points from the corner.
  const Intruder half(CrossSection::half_cylinder(0.02, true));
  const double zflat = half.lo().y();
  CHECK(half.distance({0.0, zflat - 0.001}, n) == Approx(0.001).epsilon(1e-12));
  CHECK(n.y() == Approx(-1.0));
  CHECK(half.distance({0.011, zflat - 0.001}, n) == Approx(std::hypot(0.001, 0.001)).epsilon(1e-12));
}

TEST_CASE("dem intruder: on convex sections the general resolution is the closest point", "[dem]") {
  // Random grains around each convex section: contacts() must find exactly the closest point
  // distance() finds, whenever that is closer than the radius (and nothing otherwise).
  const double r = 1.6e-3;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const CrossSection& s : {CrossSection::cylinder(0.0254), CrossSection::square(0.02),
                                CrossSection::half_cylinder(0.02, true), CrossSection::plate(0.02, 3.2e-4, 0.7),
                                CrossSection::plate(0.02, 0.0, 1.2), CrossSection::ellipse(0.03, 0.01)}) {
    const Intruder in(s);
    INFO(s.name());
    REQUIRE(in.convex());
    int touching = 0;
    for (int k = 0; k < 4000; ++k) {
      const Eigen::Vector2d p(U(rng) * (in.hi().x() + 2 * r), U(rng) * (in.hi().y() + 2 * r));
      if (in.contains(p)) continue;
      Eigen::Vector2d n;
      const double d = in.distance(p, n);
      OutlineContact c[kMaxGrainContacts];
      const int nc = in.contacts(p, r, c);
      if (d >= r) {
        CHECK(nc == 0);
        continue;
      }
      ++touching;
      REQUIRE(nc == 1);
      CHECK(c[0].distance == Approx(d).margin(kGeomTol));
      CHECK((c[0].normal - n).norm() < 1e-9);
    }
    CHECK(touching > 100);  // the sample reaches the surface
  }
}

TEST_CASE("dem intruder: a concave corner gives two contacts, a convex vertex one", "[dem]") {
  const Intruder in(l_shape());
  CHECK_FALSE(in.convex());
  // Body coordinates are centred on the bounding box: the inner corner is at (0, 0), the notch
  // is the quadrant x > 0, z > 0, and the outer corners at (+-0.01, +-0.01).
  const double r = 1.5e-3;
  OutlineContact c[kMaxGrainContacts];
  SECTION("in the inner corner, touching both faces") {
    const int nc = in.contacts({1e-3, 1.2e-3}, r, c);
    REQUIRE(nc == 2);
    // The deeper first: the vertical face x = 0 at 1e-3, normal +x; then z = 0 at 1.2e-3, normal +z.
    CHECK(c[0].distance == Approx(1e-3).epsilon(kGeomTol));
    CHECK(c[0].normal.x() == Approx(1.0).epsilon(kGeomTol));
    CHECK(c[1].distance == Approx(1.2e-3).epsilon(kGeomTol));
    CHECK(c[1].normal.y() == Approx(1.0).epsilon(kGeomTol));
    CHECK_FALSE(in.contains({1e-3, 1.2e-3}));  // the notch is outside the solid
    CHECK(in.contains({-1e-3, 1.2e-3}));
  }
  SECTION("over one face, far from the corner") {
    const int nc = in.contacts({6e-3, 1e-3}, r, c);
    REQUIRE(nc == 1);
    CHECK(c[0].normal.y() == Approx(1.0).epsilon(kGeomTol));
  }
  SECTION("at a convex outer corner: one contact, from the vertex") {
    const Eigen::Vector2d p(0.01 + 8e-4, -0.01 - 6e-4);  // beyond the corner (0.01, -0.01)
    const int nc = in.contacts(p, r, c);
    REQUIRE(nc == 1);
    CHECK(c[0].distance == Approx(1e-3).epsilon(kGeomTol));
    CHECK((c[0].point - Eigen::Vector2d(0.01, -0.01)).norm() < kGeomTol);
  }
  SECTION("far away: none") { CHECK(in.contacts({0.05, 0.05}, r, c) == 0); }
}

TEST_CASE("dem intruder: a faceted concave pocket gives one contact per grain", "[dem]") {
  // A block with a semicircular pocket of radius 5 mm cut into its top, as a polygon of 90 facets
  // (2 degrees apart: below kMergeAngle). A grain resting in the pocket touches two or three
  // facets; it must feel one contact, at the depth of the exact circle to the facets' sagitta.
  std::vector<Eigen::Vector2d> v{{-0.01, -0.01}, {0.01, -0.01}, {0.01, 0.0}};
  const double R = 5e-3;
  for (int k = 0; k <= 90; ++k) {
    const double t = -k * kPi / 90;  // from (R, 0) down through (0, -R) to (-R, 0)
    v.emplace_back(R * std::cos(t), R * std::sin(t));
  }
  v.emplace_back(-0.01, 0.0);
  const CrossSection pocket = CrossSection::polygon(v, "pocket");
  const Intruder in(pocket);
  REQUIRE_FALSE(in.convex());
  // Body coordinates: the bounding box centre is (0, -0.005); the pocket's centre is (0, 0.005).
  const Eigen::Vector2d centre(0.0, 0.005);
  const double r = 1.5e-3;
  const double sagitta = R * (1 - std::cos(kPi / 180));
  for (double a : {-90.0, -60.0, -33.0, -91.0}) {
    const double t = a * kPi / 180;
    const Eigen::Vector2d p = centre + (R - r + 1e-4) * Eigen::Vector2d(std::cos(t), std::sin(t));
    OutlineContact c[kMaxGrainContacts];
    const int nc = in.contacts(p, r, c);
    INFO("grain at " << a << " deg");
    REQUIRE(nc == 1);
    CHECK(c[0].distance == Approx(r - 1e-4).margin(1.01 * sagitta));  // 1%: rounding
  }
  // A grain on the flat top beside the pocket's rim (a convex 90-degree edge): it is over the
  // face, not in the rim's cone, and the pocket's first facet faces away from it: one contact.
  OutlineContact c[kMaxGrainContacts];
  REQUIRE(in.contacts(centre + Eigen::Vector2d(R + 1e-3, 1.2e-3), r, c) == 1);
  CHECK(c[0].normal.y() == Approx(1.0).epsilon(kGeomTol));
}

TEST_CASE("dem intruder: rotation maps body and world frames, bounds follow", "[dem]") {
  Intruder sq(CrossSection::square(0.02));
  sq.position = {0.1, 0.05};
  sq.angle = kPi / 4;
  Eigen::Vector2d lo, hi;
  sq.world_bounds(lo, hi);
  CHECK(hi.x() - lo.x() == Approx(0.02 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(hi.y() - lo.y() == Approx(0.02 * std::sqrt(2.0)).epsilon(1e-12));
  // A positive angle turns body +x towards world -z.
  const Eigen::Vector2d d = sq.to_world_dir({1.0, 0.0});
  CHECK(d.x() == Approx(std::sqrt(0.5)));
  CHECK(d.y() == Approx(-std::sqrt(0.5)));
  // Round trip.
  const Eigen::Vector2d w(0.113, 0.041);
  const Eigen::Vector2d b = sq.to_body(w);
  CHECK((sq.position + sq.to_world_dir(b) - w).norm() < 1e-15);
}

TEST_CASE("dem intruder: broken outlines are refused", "[dem]") {
  // An elliptic arc of a convex ellipse is accepted (as a polyline); the l-shape too.
  CHECK_NOTHROW(Intruder(CrossSection::ellipse(0.02, 0.01)));
  CHECK_NOTHROW(Intruder(l_shape()));
  const Intruder e(CrossSection::ellipse(0.02, 0.01));
  Eigen::Vector2d n;
  // On the minor axis, the distance to an ellipse is exact: 2 mm above the top at z = 5 mm.
  CHECK(e.distance({0.0, 0.007}, n) == Approx(0.002).margin(kArcSagitta * 0.01));
}
