// Shape optimisation with grft's gradients: the 2D cross-section of fixed area (that of the
// paper's 2.54 cm cylinder) that maximises lift at 12.5 PD (4 cm) in the wedge-model medium,
// by NLopt's gradient-based MMA against the gradient-free COBYLA, from the cylinder.
//
// Shape: a star polygon of N = 96 vertices, r(theta) = 1 + sum_k (a_k cos k theta + b_k sin k theta),
// k = 1..3, each coefficient in [-0.15, 0.15] (so r > 0.1: star-shaped, simple), scaled so its
// area is exactly the cylinder's. The gradient is grft's (integrate_gradient: d F / d vertex)
// times the parametrisation's Jacobian, checked against central differences at the start.
// Writes OUT_DIR/shape_<method>.csv (x_m,z_m) and OUT_DIR/shapes.svg (both optima and the cylinder).
//   grft_example_shape_optimisation [OUT_DIR=.]
#include <nlopt.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <grft/grft.hpp>

using namespace grft;
using Eigen::Vector2d;

namespace {
constexpr int kModes = 3, kN = 96;
using grft::kPi;  // grft/angles.hpp
constexpr double kD = 0.0254, kDepth = 0.04, kLength = 0.1;
const double kArea = kPi * kD * kD / 4;

struct Shape {
  Polygon2 poly;
  std::vector<Eigen::Matrix<double, 2, 2 * kModes>> dv;  // d vertex / d coefficients
};

// Vertices and their Jacobian for coefficients c = (a_1, b_1, ..., a_K, b_K).
Shape make_shape(const std::vector<double>& c) {
  std::vector<Vector2d> u(kN);
  std::vector<Eigen::Matrix<double, 2, 2 * kModes>> du(kN);
  for (int i = 0; i < kN; ++i) {
    const double t = 2 * kPi * i / kN;
    double r = 1;
    for (int k = 1; k <= kModes; ++k) r += c[2 * k - 2] * std::cos(k * t) + c[2 * k - 1] * std::sin(k * t);
    const Vector2d dir(std::cos(t), std::sin(t));
    u[i] = r * dir;
    for (int k = 1; k <= kModes; ++k) {
      du[i].col(2 * k - 2) = std::cos(k * t) * dir;
      du[i].col(2 * k - 1) = std::sin(k * t) * dir;
    }
  }
  // Area (shoelace) and its gradient; scale s = sqrt(A0 / area) fixes the area.
  double area = 0;
  Eigen::Matrix<double, 1, 2 * kModes> darea = Eigen::Matrix<double, 1, 2 * kModes>::Zero();
  for (int i = 0; i < kN; ++i) {
    const int j = (i + 1) % kN;
    area += 0.5 * (u[i].x() * u[j].y() - u[j].x() * u[i].y());
    darea +=
        0.5 * (du[i].row(0) * u[j].y() + u[i].x() * du[j].row(1) - du[j].row(0) * u[i].y() - u[j].x() * du[i].row(1));
  }
  const double s = std::sqrt(kArea / area);
  const Eigen::Matrix<double, 1, 2 * kModes> ds = -0.5 * s / area * darea;
  Shape sh;
  sh.dv.resize(kN);
  for (int i = 0; i < kN; ++i) {
    sh.poly.vertices.push_back(s * u[i]);
    sh.dv[i] = s * du[i] + u[i] * ds;
  }
  return sh;
}

struct Problem {
  PlateTable table = WedgeModel().to_table(1.0);
  int evaluations = 0;
  // Lift and its gradient in the coefficients.
  double lift(const std::vector<double>& c, std::vector<double>* grad) {
    ++evaluations;
    const Shape sh = make_shape(c);
    const Placement2D at{kDepth, kLength};
    if (!grad || grad->empty()) return integrate(Medium2D(table), sh.poly, at).Fz;
    const ForceGradient2D g = integrate_gradient(table, sh.poly, at);
    Eigen::Matrix<double, 1, 2 * kModes> dfz = Eigen::Matrix<double, 1, 2 * kModes>::Zero();
    for (int i = 0; i < kN; ++i) dfz += g.dF_dvertex[i].row(1) * sh.dv[i];
    for (int k = 0; k < 2 * kModes; ++k) (*grad)[k] = dfz[k];
    return g.wrench.Fz;
  }
};

double objective(const std::vector<double>& c, std::vector<double>& grad, void* data) {
  return static_cast<Problem*>(data)->lift(c, &grad);
}

void write_csv(const std::string& path, const Polygon2& p) {
  write_file_atomic(path, [&](std::ostream& o) {
    o << "# cross-section of area " << kArea << " m^2, centre " << kDepth << " m deep, motion +x\nx_m,z_m\n";
    for (const auto& v : p.vertices) o << format_double(v.x()) << ',' << format_double(v.y()) << '\n';
  });
}
}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  Problem pb;
  const std::vector<double> c0(2 * kModes, 0.0);
  // The chain rule against central differences at a generic point (not the symmetric start).
  {
    std::vector<double> c(2 * kModes), g(2 * kModes);
    for (int k = 0; k < 2 * kModes; ++k) c[k] = 0.03 * std::sin(1.7 * k + 0.3);
    pb.lift(c, &g);
    double worst = 0;
    for (int k = 0; k < 2 * kModes; ++k) {
      std::vector<double> cp = c, cm = c;
      cp[k] += 1e-6;
      cm[k] -= 1e-6;
      const double fd = (pb.lift(cp, nullptr) - pb.lift(cm, nullptr)) / 2e-6;
      worst = std::max(worst, std::abs(fd - g[k]) / (std::abs(fd) + 1e-9));
    }
    std::printf("gradient check: largest relative difference to central differences %.1e\n", worst);
  }
  std::printf("cylinder (start): lift %.4f N\n", pb.lift(c0, nullptr));
  struct Run {
    const char* name;
    nlopt::algorithm algo;
    std::vector<double> c;
    double lift = 0, seconds = 0;
    int evaluations = 0;
  } runs[] = {{"LD_MMA", nlopt::LD_MMA, c0}, {"LN_COBYLA", nlopt::LN_COBYLA, c0}};
  for (auto& r : runs) {
    nlopt::opt opt(r.algo, 2 * kModes);
    opt.set_lower_bounds(std::vector<double>(2 * kModes, -0.15));
    opt.set_upper_bounds(std::vector<double>(2 * kModes, 0.15));
    opt.set_max_objective(objective, &pb);
    opt.set_xtol_rel(1e-6);
    opt.set_ftol_rel(1e-10);
    opt.set_maxeval(2000);
    if (r.algo == nlopt::LN_COBYLA) opt.set_initial_step(0.02);
    pb.evaluations = 0;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      opt.optimize(r.c, r.lift);
    } catch (const std::exception& e) {
      std::printf("%s stopped: %s\n", r.name, e.what());
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.evaluations = pb.evaluations;
    std::printf("%-10s lift %.4f N after %d evaluations, %.2f ms; coefficients", r.name, r.lift, r.evaluations,
                1e3 * r.seconds);
    for (double x : r.c) std::printf(" %+.4f", x);
    std::printf("\n");
    write_csv(dir + "/shape_" + r.name + ".csv", make_shape(r.c).poly);
  }
  // A plot of the shapes (SVG: no plotting dependency), surface-down orientation as drawn in
  // the paper (z up, motion to the right).
  write_file_atomic(dir + "/shapes.svg", [&](std::ostream& o) {
    const double sc = 6000, cx = 200, cy = 150;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='400' height='300'>\n"
      << "<text x='10' y='20' font-size='12'>max lift at fixed area, 12.5 PD, wedge model; motion to the "
         "right</text>\n";
    const char* colours[] = {"black", "red", "blue"};
    const Polygon2 shapes[] = {make_shape(c0).poly, make_shape(runs[0].c).poly, make_shape(runs[1].c).poly};
    const char* names[] = {"cylinder", runs[0].name, runs[1].name};
    for (int s = 0; s < 3; ++s) {
      o << "<polygon fill='none' stroke='" << colours[s] << "' stroke-width='" << (s ? 1.5 : 1) << "' points='";
      for (const auto& v : shapes[s].vertices) o << cx + sc * v.x() << ',' << cy - sc * v.y() << ' ';
      o << "'/>\n<text x='10' y='" << 280 - 15 * s << "' font-size='11' fill='" << colours[s] << "'>" << names[s]
        << "</text>\n";
    }
    o << "</svg>\n";
  });
  std::printf("wrote %s/shape_LD_MMA.csv, shape_LN_COBYLA.csv, shapes.svg\n", dir.c_str());
  return 0;
}
