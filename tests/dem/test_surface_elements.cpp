// The DEM's force per surface element (surface_elements.hpp): the outline cut into pieces, each
// contact summed on its piece. References: the outline's closed-form length and normals, and
// the body's own force, which the elements must add up to in every sample (an invariance: the
// same contacts summed two ways), in a small drag of a square rod.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem_fixtures.hpp"
#include "grft/dem/intrusion.hpp"
#include "grft/dem/surface_elements.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"
#include "grft/angles.hpp"

using namespace grft::dem;
using grft::CrossSection;
using grft::test::small_bed;
using grft::test::SmallBed;

namespace {
using grft::kPi;  // grft/angles.hpp
// Lengths and sums of a few hundred pieces of a centimetre outline: rounding of 1e-2 m values.
constexpr double kGeomTol = 1e-13;
// The elements' forces and the body's are the same contacts summed in another order: rounding
// of the per-step sums, relative to the largest per-sample force.
constexpr double kSumTol = 1e-10;
}  // namespace

TEST_CASE("dem surface elements: a square's and a circle's outline cut into pieces", "[dem]") {
  const double side = 0.0254, h = 1.0 * kPD;
  const SurfaceElements sq = outline_elements(CrossSection::square(side), h);
  // Each side in ceil(side / h) = 8 equal pieces.
  REQUIRE(sq.size() == 4 * static_cast<std::size_t>(std::ceil(side / h)));
  double perimeter = 0;
  for (std::size_t e = 0; e < sq.size(); ++e) {
    perimeter += sq.area[e];
    CHECK(sq.area[e] <= h + kGeomTol);
    CHECK((sq.b[e] - sq.a[e]).norm() == Approx(sq.area[e]).margin(kGeomTol));
    // Outward: a square centred on the origin has its normal along its centroid's larger axis.
    const Eigen::Vector3d& c = sq.centroid[e];
    const Eigen::Vector3d axis = std::abs(c.x()) > std::abs(c.z()) ? Eigen::Vector3d(c.x() > 0 ? 1 : -1, 0, 0)
                                                                   : Eigen::Vector3d(0, 0, c.z() > 0 ? 1 : -1);
    CHECK((sq.normal[e] - axis).norm() < kGeomTol);
    // A point on the piece is on that piece.
    CHECK(sq.nearest_piece(c.x(), c.z()) == e);
  }
  CHECK(perimeter == Approx(4 * side).margin(kGeomTol));
  // A circle: N chords of at most h on the exact circle (one piece each), normals radial, the
  // pieces' total the regular N-gon's perimeter N d sin(pi / N).
  const double d = 0.0254;
  const SurfaceElements ci = outline_elements(CrossSection::cylinder(d), h);
  const double n = static_cast<double>(ci.size());
  double len = 0;
  for (std::size_t e = 0; e < ci.size(); ++e) {
    len += ci.area[e];
    CHECK(ci.area[e] <= h);
    CHECK(ci.normal[e].dot(ci.centroid[e].normalized()) == Approx(1.0).margin(kGeomTol));
  }
  CHECK(len == Approx(n * d * std::sin(kPi / n)).margin(kGeomTol));
  CHECK_THROWS_AS(outline_elements(CrossSection::square(side), 0.0), grft::InputError);
  CHECK_THROWS_AS(outline_elements(CrossSection::square(side), std::nan("")), grft::InputError);
}

TEST_CASE("dem surface elements: a dragged square's pieces add up to its force in every sample", "[dem]") {
  const SmallBed& bed = small_bed();
  const CrossSection sq = CrossSection::square(2.5 * kPD);
  IntrusionConfig c;
  c.depth = 4 * kPD;
  c.motion = {MotionSegment{{0.1, 0.0}, 0.0, 0.036}};
  c.length = bed.world->box().ly;
  c.start_x = 0.3 * bed.world->box().lx;
  c.element_size = 0.5 * kPD;
  const IntrusionResult r = intrude(*bed.world, bed.report.surface_z, sq, c);
  const SurfaceElements& el = r.elements;
  REQUIRE(el.size() == 4 * 5);
  REQUIRE(el.samples() == r.time.size());
  double scale = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k) scale = std::max(scale, std::hypot(r.fx_at(k), r.fz_at(k)));
  REQUIRE(scale > 0.0);
  for (std::size_t k = 0; k < el.samples(); ++k) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t e = 0; e < el.size(); ++e) {
      sum += el.force_at(k, e);
      // No rotation: a centroid's depth is the origin's less its height, to rounding.
      CHECK(el.depth_at(k, e) == Approx(r.depth[k] - el.centroid[e].z()).margin(1e-12));
    }
    INFO("sample " << k);
    CHECK(std::abs(sum.x() - r.fx_at(k)) < kSumTol * scale);
    CHECK(std::abs(sum.z() - r.fz_at(k)) < kSumTol * scale);
    CHECK(sum.y() == 0.0);
  }
  // Physics: over the run, the leading face (normal +x) resists the motion (F_x < 0) and carries
  // more drag than the trailing face (normal -x), which the grains barely touch at 0.1 m/s.
  const SegmentSummary& s = r.segments[0];
  REQUIRE(s.has_stats);
  const std::vector<ElementMean> m = element_means(el, element_window(r, s, kPD));
  double lead = 0, trail = 0;
  for (std::size_t e = 0; e < el.size(); ++e) {
    if (el.normal[e].x() > 0.5) lead += m[e].force.x();
    if (el.normal[e].x() < -0.5) trail += m[e].force.x();
  }
  INFO("leading face F_x " << lead << " N, trailing face " << trail << " N");
  CHECK(lead < 0.0);
  CHECK(std::abs(trail) < 0.5 * std::abs(lead));
  // The window means add up to the body's mean over the same samples.
  const std::vector<std::size_t> win = element_window(r, s, kPD);
  REQUIRE(win.front() == s.steady_from);
  double fx = 0, sum = 0;
  for (const std::size_t k : win) fx += r.fx_at(k);
  fx /= static_cast<double>(win.size());
  for (std::size_t e = 0; e < el.size(); ++e) sum += m[e].force.x();
  CHECK(std::abs(sum - fx) < kSumTol * scale);
}

TEST_CASE("dem surface elements: a tilted or turning body's pieces follow it", "[dem]") {
  // A 3 x 1 PD bar tilted 0.6 rad and dragged, and the same bar turning in place by 0.6 rad:
  // the contacts are turned back into the body's frame, so the pieces add up to the body's
  // force and each piece is loaded from outside.
  const SmallBed& bed = small_bed();
  const double u = kPD;
  const CrossSection bar = CrossSection::polygon(
      {{-1.5 * u, -0.5 * u}, {1.5 * u, -0.5 * u}, {1.5 * u, 0.5 * u}, {-1.5 * u, 0.5 * u}}, "bar");
  const bool turning = GENERATE(false, true);
  IntrusionConfig c;
  c.depth = 4 * kPD;
  c.angle = turning ? 0.0 : 0.6;
  c.motion = {turning ? MotionSegment{{0.0, 0.0}, -20.0, 0.03} : MotionSegment{{0.1, 0.0}, 0.0, 0.02}};
  c.length = bed.world->box().ly;
  c.start_x = (turning ? 0.5 : 0.4) * bed.world->box().lx;
  c.element_size = kPD;
  const IntrusionResult r = intrude(*bed.world, bed.report.surface_z, bar, c);
  INFO((turning ? "turning" : "tilted and dragged") << ", angle at the end " << r.angle.back() << " rad");
  const SurfaceElements& el = r.elements;
  double scale = 0;
  for (std::size_t k = 0; k < r.time.size(); ++k) scale = std::max(scale, std::hypot(r.fx_at(k), r.fz_at(k)));
  // Grains push on a piece, never pull: the force on it has a negative component along its
  // outward normal, turned to the world by the body's angle (intruder.hpp's convention). A
  // contact put on the wrong piece (the angle turned the wrong way: 1.2 rad off) loads pieces
  // from outside: 90% of the inward part when tilted, measured. Friction, corners and the
  // angle's change within a sample leave a small outward part; kOutward bounds it.
  constexpr double kOutward = 0.05;
  double inward = 0, outward = 0, total = 0;
  for (std::size_t k = 0; k < el.samples(); ++k) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const double ca = std::cos(r.angle[k]), sa = std::sin(r.angle[k]);
    for (std::size_t e = 0; e < el.size(); ++e) {
      const Eigen::Vector3d f = el.force_at(k, e), n = el.normal[e];
      sum += f;
      const double fn = f.x() * (n.x() * ca + n.z() * sa) + f.z() * (-n.x() * sa + n.z() * ca);
      (fn < 0 ? inward : outward) += std::abs(fn);
      total += f.norm();
    }
    CHECK(std::abs(sum.x() - r.fx_at(k)) < kSumTol * scale);
    CHECK(std::abs(sum.z() - r.fz_at(k)) < kSumTol * scale);
  }
  INFO("normal force on the pieces: inward " << inward << ", outward " << outward << " (N, summed), of |F| " << total);
  CHECK(outward < kOutward * inward);
}
