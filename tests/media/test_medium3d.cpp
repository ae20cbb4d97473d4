#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <fstream>
#include <random>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Vector3d;

namespace {
template <class Law>
Vector3d eval(const Law& law, const Vector3d& n, const Vector3d& v) {
  const Stress3 k = law.stress(n.x(), n.y(), n.z(), v.x(), v.y(), v.z());
  return {k.x, k.y, k.z};
}
Vector3d random_unit(std::mt19937& g) {
  std::normal_distribution<double> d;
  Vector3d v(d(g), d(g), d(g));
  return v.normalized();
}
// Edge normals (vertical, in the plane of motion x-z, along z x x, on the 3D-RFT's tie-breaks),
// then 2000 random ones.
constexpr std::size_t kEdgeNormals = 11;
std::vector<Vector3d> test_normals(std::mt19937& g) {
  std::vector<Vector3d> n = {{0, 0, 1},     {0, 0, -1},         {1, 0, 0},         {-1, 0, 0},
                             {0, 1, 0},     {0, -1, 0},         {1e-13, 0, 1},     {-1e-13, 1, 0},
                             {1, 0, 1e-13}, {1, 1e-13, -1e-13}, {-1e-12, 0.6, 0.8}};
  for (auto& v : n) v.normalize();
  for (int k = 0; k < 2000; ++k) n.push_back(random_unit(g));
  return n;
}
// Li's tabulated speed fractions against the exact ones, as a fraction of the law's scale
// |k(x, x)| (derived in the test "both tabulated forms against the published angle rules").
constexpr double kLiTables = 1.1e-4;
}  // namespace

TEST_CASE("3D-RFT: published generic values", "[medium3d][rft3d]") {
  // The sheet gives 6 decimals: compare to 1e-6.
  struct Case {
    double b, g, p, r, t, z;
  };
  const Case cases[] = {{0, kPi / 2, 0, 0, 0, 0.875761},
                        {kPi / 2, 0, 0, -0.191842, 0, 0.074614},
                        {kPi / 4, kPi / 4, kPi / 4, -0.382556, -0.108201, 0.634836}};
  for (const auto& c : cases) {
    const auto a = Rft3D::generic(c.b, c.g, c.p);
    CHECK(a[0] == Approx(c.r).margin(1e-6));
    CHECK(a[1] == Approx(c.t).margin(1e-6));
    CHECK(a[2] == Approx(c.z).margin(1e-6));
  }
  const auto m = Rft3D::generic(-kPi / 2, 0, 0);  // the other side of the quadrant jump
  CHECK(m[0] == Approx(-0.229).margin(1e-3));
  CHECK(m[2] == Approx(0.089).margin(1e-3));
}

TEST_CASE("3D-RFT: the shipped coefficient file equals the compiled-in table", "[medium3d][rft3d][data]") {
  std::istringstream in(read_file(test::source_path("data/coefficients/rft3d_agarwal2023.csv")));
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;
    std::istringstream ls(line);
    std::string cell;
    std::getline(ls, cell, ',');
    for (int k = 0; k < 20; ++k) {
      std::getline(ls, cell, ',');
      double v = 0;
      REQUIRE(parse_double(cell, v));
      CHECK(v == kRft3dCoefficients[row][k]);
    }
    ++row;
  }
  CHECK(row == 3);
}

TEST_CASE("3D-RFT: the trig-free kernel equals the published angle rules", "[medium3d][rft3d]") {
  // Independent implementation of the sheet's definitions with acos/atan2, then the cap.
  const Rft3D law;
  const double mu = law.parameters().mu_surface, xi = law.xi_n();
  std::mt19937 g(11);
  for (int k = 0; k < 2000; ++k) {
    const Vector3d n = random_unit(g), v = random_unit(g);
    const Vector3d zh(0, 0, 1);
    Vector3d r(v.x(), v.y(), 0);
    r.normalize();
    const Vector3d th = zh.cross(r);
    const double nr = n.dot(r), nz = n.z();
    double beta;
    if (nr >= 0 && nz >= 0) beta = -std::acos(nz);
    else if (nr >= 0) beta = kPi - std::acos(nz);
    else if (nz >= 0) beta = std::acos(nz);
    else beta = -kPi + std::acos(nz);
    double gamma = std::acos(std::min(1.0, v.dot(r)));
    if (v.z() > 0) gamma = -gamma;
    // The published implementation's branch: psi = atan(n.theta / n.r) in [-pi/2, pi/2] (at
    // n.r = 0, atan of +-inf).
    const double psi = std::atan(n.dot(th) / n.dot(r));
    const auto a = Rft3D::generic(beta, gamma, psi);
    const Vector3d ag = a[0] * r + a[1] * th + a[2] * zh;
    const Vector3d an = ag.dot(n) * n, at = ag - an;
    const double cap = at.norm() > 0 ? std::min(mu * an.norm() / at.norm(), 1.0) : 1.0;
    const Vector3d expect = xi * (an + cap * at);
    INFO("n " << n.transpose() << " v " << v.transpose());
    REQUIRE((eval(law, n, v) - expect).norm() <= 1e-12 * xi);
  }
  CHECK(law.xi_n() == Approx(1530 * 9.81 * (894 * 0.36 * 0.36 * 0.36 - 386 * 0.36 * 0.36 + 89 * 0.36)));
}

TEST_CASE("3D-RFT: tie-break at n_z = 0 makes rounding noise harmless", "[medium3d][rft3d]") {
  const Rft3D law;
  const Vector3d v(1, 0, 0);
  const Vector3d a = eval(law, Vector3d(1, 0, 0), v), b = eval(law, Vector3d(1, 0, -1e-17).normalized(), v),
                 c = eval(law, Vector3d(1, 0, 1e-17).normalized(), v);
  CHECK((a - b).norm() <= 1e-12 * a.norm());
  CHECK((a - c).norm() <= 1e-12 * a.norm());
  CHECK(a.x() < 0);  // vertical plate moving along +x: drag against the motion
}

TEST_CASE("Li 2013 in 3D reduces to the 2D law in the plane of motion", "[medium3d][li2013]") {
  const Li2013 li2;
  const Li3D li(li2);
  CHECK(Li3D::f1_exact(0.0) == Approx(0.0).margin(1e-12));
  CHECK(Li3D::f1_exact(1.0) == Approx(1.0).epsilon(1e-6));
  CHECK(Li3D::f23_exact(0.0) == Approx(0.0).margin(1e-12));
  CHECK(Li3D::f23_exact(1.0) == Approx(1.0).epsilon(1e-6));
  for (int i = 1; i < 180; ++i) {
    const double a = deg2rad(i);
    const Vector3d n(std::sin(a), 0, -std::cos(a));
    const Vector3d k = eval(li, n, Vector3d(1, 0, 0));
    const auto k2 = li2.horizontal_per_depth(a);
    // f23(1) from a 1025-node table: within 1e-6 of 1.
    CHECK(k.x() == Approx(k2[0]).epsilon(2e-6));
    CHECK(k.z() == Approx(k2[1]).epsilon(2e-6));
    CHECK(k.y() == Approx(0.0).margin(1e-9 * li2.zeta()));
  }
  // Moving the other way, the mirrored element feels the mirrored force.
  const Vector3d n(std::sin(0.7), 0, -std::cos(0.7)), m(-n.x(), 0, n.z());
  const Vector3d f = eval(li, n, Vector3d(1, 0, 0)), fm = eval(li, m, Vector3d(-1, 0, 0));
  CHECK(fm.x() == Approx(-f.x()));
  CHECK(fm.z() == Approx(f.z()));
}

TEST_CASE("plate table in 3D: projection rule and resampling error", "[medium3d][table]") {
  const PlateTable t = WedgeModel().to_table(1.0);
  const PlateTable3D law(t);
  std::mt19937 g(5);
  const Vector3d v = Vector3d(1, 0.4, 0).normalized();
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    Vector3d n = random_unit(g);
    if (n.dot(v) <= 0) n = -n;
    const auto e = law.stress_exact(n.data(), v.data());
    const Vector3d ex(e[0], e[1], e[2]);
    worst = std::max(worst, (eval(law, n, v) - ex).norm() / (std::abs(t.sigma(kPi / 2)) / t.depth()));
  }
  // Linear interpolation on 2049 nodes of the diamond angle: error ~ (dp)^2 |k''| / 8, largest
  // where sigma rises steeply from 0 near alpha = 0 (measured 9.5e-5 of the 90-degree stress;
  // the grid holds k / (sin a + |cos a|), 9.2e-5 when it held k).
  CHECK(worst < 2e-4);
  // Normal along u x z (a rod's end cap): nothing. In-plane: the 2D law.
  const Vector3d side = Vector3d(0, 0, 1).cross(v);
  CHECK(eval(law, side, v).norm() == 0.0);
  const auto k2 = t.horizontal_per_depth(deg2rad(30));
  const Vector3d k = eval(law, Vector3d(std::sin(deg2rad(30)), 0, -std::cos(deg2rad(30))), Vector3d(1, 0, 0));
  CHECK(k.x() == Approx(k2[0]).epsilon(1e-5));
  CHECK(k.z() == Approx(k2[1]).epsilon(1e-5));
}

TEST_CASE("every 3D law: the motion-frame form equals the law at v = x, and the law turns with the yaw", "[medium3d]") {
  // The evaluator's horizontally translating kernel evaluates Law::along_x(n) in the frame whose
  // x axis is the motion, which rests on two facts checked here: along_x(n) is stress(n, x),
  // and each law is invariant under rotations about z: stress(Q n, Q x) = Q stress(n, x) for
  // any yaw Q. Tolerances: kRound of the law's scale where the same formulas and tables are
  // evaluated (the series is summed in another order, the rotated inputs differ by rounding, and
  // every law is Lipschitz away from its tie-break at n . v = -1e-12 and |n_z| = 1e-12, which
  // random normals do not meet). Li's along_x reads its speed fractions from tables in the
  // diamond angle of e2 instead of in e2's components: see the next test. The edge normals
  // (vertical, in the plane of motion, along z x v, on the tie-breaks) skip the yaw check.
  const PlateTable3D table(WedgeModel().to_table(1.0));
  const Li3D li;
  const Rft3D rft;
  constexpr double kRound = 1e-12;
  std::mt19937 g(21);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  const Vector3d x(1, 0, 0);
  const std::vector<Vector3d> normals = test_normals(g);
  auto check = [&](const auto& law, double scale, double tol, const char* name) {
    for (std::size_t i = 0; i < normals.size(); ++i) {
      const Vector3d& n = normals[i];
      INFO(name << ", n = " << n.transpose());
      const Stress3 a = law.along_x(n.x(), n.y(), n.z());
      const Vector3d ka(a.x, a.y, a.z), k = eval(law, n, x);
      CHECK((ka - k).norm() <= tol * scale);
      if (i < kEdgeNormals) continue;
      const Eigen::Matrix3d Q = Eigen::AngleAxisd(yaw(g), Vector3d::UnitZ()).toRotationMatrix();
      CHECK((eval(law, Q * n, Q * x) - Q * k).norm() <= kRound * scale);
    }
  };
  check(table, eval(table, x, x).norm(), kRound, "table");
  check(rft, eval(rft, x, x).norm(), kRound, "3D-RFT");
  // Li: both forms within their tables' bounds of the exact law (next test), so of each other.
  check(li, eval(li, x, x).norm(), 2 * kLiTables, "Li");
  // A generic table: the same speed-fraction tables as Li (2 kLiTables of a scale of the same
  // size) and the same grid row (gamma = 0) in both forms.
  const Generic3D gen(test::dem_generic());
  check(gen, eval(gen, x, x).norm(), 2 * kLiTables, "generic");
}

TEST_CASE("Li 2013 in 3D: both tabulated forms against the published angle rules at v = x", "[medium3d][li2013]") {
  // Reference: the Treers decomposition with atan2 angles, Li's generic(beta, gamma) and the
  // exact tanh/atanh speed fractions, for leading normals (n_x > 0, so gamma = 0). stress(n, x)
  // reads f1 and f23 from tables in e2_y and |e2_x|; along_x from tables in the diamond angle
  // of e2. Their linear interpolation errors, sampled offline at 2e5 points: f1 6.4e-7 and
  // 1.8e-6, f23 7.3e-5 and 7.0e-5 (f23's steep end next to zero speed; 1025 nodes per unit in
  // both). So |k - k_exact| <= zeta (|alpha_y| df1 + |(alpha_x, alpha_z)| df23), which with
  // df1 = 2e-6, df23 = 7.5e-5 and the largest |(alpha_x, alpha_z)| over beta is kLiTables of
  // the scale (asserted below), plus rounding. Li as published (tension allowed): the
  // reference is the published formula.
  const Li3D li(test::li_published());
  const Li2013& L = li.law();
  const double ay = L.generic(0.0, 0.0)[0];
  double amax = 0;
  for (int i = 0; i <= 3600; ++i) {
    const auto a = L.generic(-kPi + 2 * kPi * i / 3600, 0.0);
    amax = std::max(amax, std::hypot(a[0], a[1]));
  }
  const Vector3d x(1, 0, 0);
  const double scale = eval(li, x, x).norm();
  const double bound = L.zeta() * (std::abs(ay) * 2e-6 + amax * 7.5e-5);
  REQUIRE(bound <= kLiTables * scale);
  std::mt19937 g(22);
  int checked = 0;
  for (const Vector3d& n : test_normals(g)) {
    const double nh = std::hypot(n.x(), n.y());
    if (!(n.x() > 0) || nh <= 1e-12) continue;
    const double e2x = n.x() / nh, e2y = n.y() / nh;
    const auto a = L.generic(std::atan2(n.z(), nh) + kPi / 2, 0.0);
    const double f1 = Li3D::f1_exact(std::abs(e2y)), f23 = Li3D::f23_exact(e2x);
    const double side = -(e2y > 0 ? 1.0 : (e2y < 0 ? -1.0 : 0.0)) * f1 * ay;  // s1 = v . e1 = e2_y
    const Vector3d exact =
        L.zeta() * Vector3d(side * e2y - f23 * a[0] * e2x, -side * e2x - f23 * a[0] * e2y, f23 * a[1]);
    INFO("n = " << n.transpose());
    const Stress3 q = li.along_x(n.x(), n.y(), n.z());
    CHECK((Vector3d(q.x, q.y, q.z) - exact).norm() <= bound + 1e-12 * scale);
    CHECK((eval(li, n, x) - exact).norm() <= bound + 1e-12 * scale);
    ++checked;
  }
  CHECK(checked > 900);
}

TEST_CASE("every 3D law: a vertical plate moving horizontally feels drag against the motion",
          "[medium3d][convention]") {
  const PlateTable3D table(WedgeModel().to_table(1.0));
  const Li3D li;
  const Rft3D rft;
  const Generic3D gen(test::dem_generic());
  for (double yaw : {0.0, 0.7, 2.0, -2.9}) {
    const Vector3d v(std::cos(yaw), std::sin(yaw), 0);
    CHECK(eval(table, v, v).dot(v) < 0);
    CHECK(eval(li, v, v).dot(v) < 0);
    CHECK(eval(rft, v, v).dot(v) < 0);
    CHECK(eval(gen, v, v).dot(v) < 0);
  }
  CHECK(eval(gen, Vector3d(0, 0, -1), Vector3d(0, 0, -1)).z() > 0);
  // Pushed straight down, a horizontal plate is pushed up (Li, 3D-RFT).
  CHECK(eval(li, Vector3d(0, 0, -1), Vector3d(0, 0, -1)).z() > 0);
  CHECK(eval(rft, Vector3d(0, 0, -1), Vector3d(0, 0, -1)).z() > 0);
}

namespace {
// |k(n + e) - k(n)| for a step e of size eps in n (renormalised), over the law's scale: a
// Lipschitz bound of kLipschitz holds wherever the law is continuous (its derivatives in n
// are O(1-10) times its scale); a jump of the law gives O(1) / eps, 1e7 times more.
constexpr double kLipschitz = 100.0;
template <class Law>
double jump(const Law& law, const Vector3d& n0, const Vector3d& n1, const Vector3d& v, double scale) {
  return (eval(law, n1.normalized(), v) - eval(law, n0.normalized(), v)).norm() / scale;
}
}  // namespace

TEST_CASE("every 3D law: continuous in n at fixed v wherever the face leads (3D-RFT: but at n_z = 0)",
          "[medium3d][continuity]") {
  const Rft3D rft;
  const Li3D li;
  const PlateTable3D table(test::wedge_table());
  const Generic3D gen(test::dem_generic());
  const double s_gen = eval(gen, Vector3d(1, 0, 0), Vector3d(1, 0, 0)).norm();
  const double s_rft = rft.xi_n(), s_li = li.law().zeta(),
               s_tab = eval(table, Vector3d(1, 0, 0), Vector3d(1, 0, 0)).norm();
  SECTION("across n . r = 0, moving 45 degrees down (issue 17: the published psi branch)") {
    // A face tilted back (n . r < 0) still leads when it looks down and the motion has a
    // downward part. With psi by atan2 the 3D-RFT's horizontal term flipped sign here.
    const double eps = 1e-9;
    const Vector3d v = Vector3d(1, 0, -1).normalized();
    for (const Vector3d& base : {Vector3d(0, 0.8, -0.6), Vector3d(0, -0.3, -0.9), Vector3d(0, 0.99, -0.1)}) {
      const Vector3d a = base + Vector3d(eps, 0, 0), b = base - Vector3d(eps, 0, 0);
      REQUIRE(a.normalized().dot(v) > 0.05);
      REQUIRE(b.normalized().dot(v) > 0.05);
      INFO("n " << base.transpose());
      CHECK(jump(rft, a, b, v, s_rft) <= kLipschitz * 2 * eps);
      CHECK(jump(li, a, b, v, s_li) <= kLipschitz * 2 * eps);
    }
  }
  SECTION("random leading faces and velocities, a small step in n") {
    std::mt19937 g(23);
    const double eps = 1e-7;
    int tested = 0;
    for (int k = 0; k < 4000; ++k) {
      const Vector3d n = random_unit(g), v = random_unit(g), e = eps * random_unit(g);
      const Vector3d vh = Vector3d(v.x(), v.y(), 0).normalized();
      if (n.dot(v) > 0.05 && (n + e).normalized().dot(v) > 0.05) {
        INFO("n " << n.transpose() << " v " << v.transpose());
        // The 3D-RFT's fit jumps at n_z = 0 (beta = +-pi/2): documented, stays.
        if (std::abs(n.z()) > 1e-3) CHECK(jump(rft, n, n + e, v, s_rft) <= kLipschitz * eps);
        // Li's e2 is undefined for a vertical normal.
        if (std::hypot(n.x(), n.y()) > 1e-3) {
          CHECK(jump(li, n, n + e, v, s_li) <= kLipschitz * eps);
          CHECK(jump(gen, n, n + e, v, s_gen) <= kLipschitz * eps);  // bilinear: continuous
        }
        ++tested;
      }
      if (n.dot(vh) > 0.05 && (n + e).normalized().dot(vh) > 0.05)
        CHECK(jump(table, n, n + e, vh, s_tab) <= kLipschitz * eps);
    }
    CHECK(tested > 1000);
  }
}

// ------------------------------------------------------------------ generic tables in 3D

namespace {
// Largest |(alpha_x, alpha_z)| of a generic table over a fine sweep of its domain: the scale
// its interpolation and resampling errors are stated in.
double largest_alpha(const GenericTable& t) {
  double a = 0;
  for (int i = 0; i <= 180; ++i)
    for (int j = 0; j <= 180; ++j) {
      const auto v = t.alpha(deg2rad(i - 90.0), deg2rad(j - 90.0));
      a = std::max(a, std::hypot(v[0], v[1]));
    }
  return a;
}
}  // namespace

TEST_CASE("generic table in 3D: the resampled grid against the table's own interpolant", "[medium3d][generic]") {
  // Generic3D reads alpha_x, alpha_z bilinearly from a grid uniform in the diamond angles of
  // beta and gamma; the reference is the table's Hermite interpolant at the same angles
  // (GenericTable::alpha). At the grid's nodes the values as stored, in float; between them
  // within the stated kResampleBound of the table's largest |alpha|, on Li's smooth form and
  // on the DEM's measured table (steeper: it holds noise).
  const GenericTable li = GenericTable::from_li2013(Li2013(), 15.0);
  for (const GenericTable* t : {&li, &test::dem_generic()}) {
    const Generic3D g(*t);
    const double scale = largest_alpha(*t);
    INFO("table source " << t->metadata().get("source") << ", largest |alpha| " << scale);
    const int n = g.cells();
    double at_nodes = 0;
    for (int i = 0; i <= n; i += 3)
      for (int j = 0; j <= n; j += 5) {
        const double pb = 2.0 * i / n - 1, pg = 2.0 * j / n - 1;
        const auto a = g.at_diamond(pb, pg);
        const auto e = t->alpha(Generic3D::angle_of(pb), Generic3D::angle_of(pg));
        at_nodes = std::max({at_nodes, std::abs(a.x - e[0]), std::abs(a.z - e[1])});
      }
    // The cells hold floats (Generic3D::cell_): at a node, the node value rounded once.
    CHECK(at_nodes <= 0x1p-24 * scale);
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    double worst = 0;
    for (int k = 0; k < 20000; ++k) {
      const double pb = U(rng), pg = U(rng);
      const auto a = g.at_diamond(pb, pg);
      const auto e = t->alpha(Generic3D::angle_of(pb), Generic3D::angle_of(pg));
      worst = std::max(worst, std::hypot(a.x - e[0], a.z - e[1]) / scale);
    }
    INFO("largest resampling error " << worst << " of the largest |alpha|");
    CHECK(worst <= Generic3D::kResampleBound);
  }
}

TEST_CASE("generic table in 3D: Li 2013's formula tabulated gives Li3D in every direction", "[medium3d][generic]") {
  // The test: a generic table made from Li's own formula reproduces Li3D everywhere,
  // to the table's interpolation bound (test_generic_table.cpp: 3.5e-3 zeta at 15 degrees)
  // plus the resampling bound, times the speed fraction f23 <= 1; the lateral term (alpha_y =
  // alpha_x(0, 0), a node of the table) and the speed-fraction tables are the same in both.
  // Li as published: a generic table holds Li's alpha_x, alpha_z, not its tension rule.
  const Li2013 law = test::li_published();
  const Li3D li(law);
  const GenericTable t = GenericTable::from_li2013(law, 15.0);
  const Generic3D g(t);
  const double bound = 3.5e-3 * law.zeta() + Generic3D::kResampleBound * largest_alpha(t);
  std::mt19937 rng(32);
  int leading = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3d n = random_unit(rng), v = random_unit(rng);
    if (n.dot(v) <= 0) continue;  // the laws' leading elements
    ++leading;
    INFO("n " << n.transpose() << " v " << v.transpose());
    CHECK((eval(g, n, v) - eval(li, n, v)).norm() <= bound);
  }
  CHECK(leading > 9000);
  // The edge normals too (vertical, in the plane of motion, along z x v, the tie-breaks).
  for (const Vector3d& n : test_normals(rng))
    for (const Vector3d& v : {Vector3d(1, 0, 0), Vector3d(0, 0, -1), Vector3d(0.6, 0, -0.8), Vector3d(0, 1, 0)}) {
      INFO("edge n " << n.transpose() << " v " << v.transpose());
      CHECK((eval(g, n, v) - eval(li, n, v)).norm() <= bound);
    }
}

TEST_CASE("generic table in 3D: the plane of motion is the 2D law, and the mirror holds", "[medium3d][generic]") {
  // A long rod's element in the plane of motion (n and v in x-z) feels the 2D law of the same
  // table: (f_x, f_z) = (-alpha_x, alpha_z)(beta, gamma) (medium.hpp's per_depth), where beta
  // is the element's plate angle and gamma the motion's direction; f23(1) = 1 from a 1025-node
  // table (2e-6), and the resampling bound. Moving in the mirrored direction, the mirrored
  // element feels the mirrored force to rounding (the fold is exact).
  const GenericTable& t = test::dem_generic();
  const Generic3D g(t);
  const double scale = largest_alpha(t), tol = 2e-6 * scale + Generic3D::kResampleBound * scale;
  for (int ib = -18; ib <= 18; ++ib)
    for (int ig = -6; ig <= 6; ++ig) {
      const double beta = deg2rad(10.0 * ib), gamma = deg2rad(15.0 * ig);
      const Vector3d n(std::sin(beta), 0, -std::cos(beta)), v(std::cos(gamma), 0, -std::sin(gamma));
      if (n.dot(v) <= 1e-9) continue;
      const auto a = t.alpha(beta, gamma);
      const Vector3d k = eval(g, n, v);
      INFO("beta " << 10 * ib << " gamma " << 15 * ig);
      CHECK(std::abs(k.x() - -a[0]) <= tol);
      CHECK(std::abs(k.z() - a[1]) <= tol);
      CHECK(std::abs(k.y()) <= 1e-12 * scale);
      const Vector3d m(-n.x(), 0, n.z()), w(-v.x(), 0, v.z());
      const Vector3d km = eval(g, m, w);
      CHECK(std::abs(km.x() + k.x()) <= 1e-12 * scale);
      CHECK(std::abs(km.z() - k.z()) <= 1e-12 * scale);
    }
  // Refused: an odd or too small grid.
  CHECK_THROWS_AS(Generic3D(t, 7), InputError);
  CHECK_THROWS_AS(Generic3D(t, 33), InputError);
}

TEST_CASE("Li 2013 in 3D: the tension rule, in both kernels' forms", "[medium3d][li2013][tension]") {
  // The default law against the published one (TensionRule::allowed) for random leading
  // elements and velocities: k . n <= 0 always (to rounding of |k|); where the published stress
  // pushes the face in, the same stress; else the same tangential part. The motion-frame form
  // (along_x) clips the same way.
  const Li3D clipped, published(test::li_published());
  std::mt19937 rng(41);
  int pulled = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3d n = random_unit(rng), v = random_unit(rng);
    if (n.dot(v) <= 0) continue;
    const Vector3d c = eval(clipped, n, v), p = eval(published, n, v);
    const double tol = 1e-12 * std::max(p.norm(), 1.0);
    INFO("n " << n.transpose() << " v " << v.transpose());
    CHECK(c.dot(n) <= tol);
    CHECK((c - c.dot(n) * n - (p - p.dot(n) * n)).norm() <= tol);
    if (p.dot(n) <= 0) CHECK((c - p).norm() <= tol);
    else ++pulled;
    const Stress3 a = clipped.along_x(n.x(), n.y(), n.z());
    CHECK(Vector3d(a.x, a.y, a.z).dot(n) <= tol);
  }
  CHECK(pulled > 1000);
}

TEST_CASE("the law's underside weight: 0.85 for a DEM generic table's whole plate, the plain sum for every other law",
          "[medium3d][generic][underside]") {
  // The model-error benchmark's per-law decision (docs/model_error.md, "Shadowing"): its
  // held-out test chose 0.85 for the DEM generic table's whole plate on each half of the cases
  // alone, and rejected the correction for the leading face, the plate table and the 3D-RFT.
  const GenericTable& dem = test::dem_generic();
  CHECK(dem.default_underside_weight() == kDemWholeUndersideWeight);
  CHECK(kDemWholeUndersideWeight == 0.85);
  const GenericTable lead =
      GenericTable::read_csv(test::source_path("data/tables/generic_glass_ding2011.csv"), GenericFace::leading);
  CHECK(lead.default_underside_weight() == 1.0);
  CHECK(GenericTable::from_li2013(Li2013(), 15.0).default_underside_weight() == 1.0);  // Li's own law
  // The same rows from another source (an experiment's maps): no evidence for it, the plain sum.
  TableMetadata meta = dem.metadata();
  meta.set("source", "experiment");
  CHECK(GenericTable(dem.rows(), meta).default_underside_weight() == 1.0);
  // Through both media variants.
  CHECK(default_underside_weight(Medium3D(Generic3D(dem))) == kDemWholeUndersideWeight);
  CHECK(default_underside_weight(Medium3D(Generic3D(lead))) == 1.0);
  CHECK(default_underside_weight(Medium3D(Li3D())) == 1.0);
  CHECK(default_underside_weight(Medium3D(Rft3D())) == 1.0);
  CHECK(default_underside_weight(Medium3D(PlateTable3D(test::dem_table()))) == 1.0);
}
