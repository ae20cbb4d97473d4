// Speed against error for the 3D evaluator: mesh sum at increasing resolution against the GSL
// quadrature over the exact surface (grft/body/reference3d.hpp), per model (plate table from the
// wedge model, Li 2013 via Treers, 3D-RFT), on
//   sphere-half   a sphere (R 2 cm) half submerged, moving +x (UV mesh, rings = segments/2 + 1)
//   sphere-deep   the same sphere 5 cm deep
//   box           a box 3 x 10 x 2 cm, 5 cm deep, yawed 30 deg (flat faces: exact at any cell)
//   stl-cylinder  a capped cylinder (D 2.54 cm, L 10 cm: curved side, sharp rims), axis tilted
//                 0.5 rad and yawed 0.4 rad, 5 cm deep, written to a binary STL at each
//                 resolution and read back through grft::mesh (CGAL) as a user's file would be
// Prints CSV: body,model,segments,elements,rel_err_Fx,rel_err_Fz,rel_err_F,ref_err_F,Fx_N,Fz_N,
// ns_per_eval,ns_per_element,runs,machine (ref_err_F: GSL's estimate for the reference, relative).
// Usage: grft_bench_mesh_resolution_3d [OUT_DIR for the STL files, default /tmp]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <grft/grft.hpp>
#include <grft/mesh/mesh_io.hpp>

#include "timing.hpp"

using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// A closed form for a fully submerged box: every face is flat, so the stress is constant on it
// and the depth linear: force = k(n, v) * depth(centroid) * area on each leading face.
Vector3d box_force(const Medium3D& law, const Vector3d& size, const Matrix3d& R, double depth, const Vector3d& v) {
  Vector3d F = Vector3d::Zero();
  const Vector3d vh = v.normalized();
  for (int ax = 0; ax < 3; ++ax)
    for (double s : {1.0, -1.0}) {
      const Vector3d n = s * R.col(ax);
      if (!leads(law, n.dot(vh))) continue;
      const double area = size[(ax + 1) % 3] * size[(ax + 2) % 3];
      const double d = depth - (0.5 * size[ax] * n).z();
      const Stress3 k =
          std::visit([&](const auto& l) { return l.stress(n.x(), n.y(), n.z(), vh.x(), vh.y(), vh.z()); }, law);
      F += Vector3d(k.x, k.y, k.z) * d * area;
    }
  return F;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  const std::string mach = bench::machine();
  const PlateTable wedge = WedgeModel().to_table(1.0);
  const struct {
    const char* name;
    Medium3D law;
  } models[] = {{"table", PlateTable3D(wedge)}, {"li2013", Li3D()}, {"rft3d", Rft3D()}};
  const Vector3d v(0.1, 0, 0);
  std::printf("body,model,segments,elements,rel_err_Fx,rel_err_Fz,rel_err_F,ref_err_F,Fx_N,Fz_N,ns_per_eval,"
              "ns_per_element,runs,machine\n");
  volatile double sink = 0;
  auto row = [&](const char* body, const char* model, int seg, const TriMesh& mesh, const Medium3D& law,
                 const Pose& X, const Vector3d& ref, double ref_err) {
    const Evaluator ev(std::make_shared<const Surface>(mesh), law);
    auto ws = ev.make_workspace();
    Twist V;
    V.v_WB = v;
    const Wrench3D w = ev.evaluate(X, V, {}, ws);
    const std::size_t n = mesh.faces.size();
    const int reps = static_cast<int>(std::max<std::size_t>(3, 2000000 / n));
    const double ns = bench::median_ns([&] { sink = sink + ev.evaluate(X, V, {}, ws).F.x(); }, reps);
    std::printf("%s,%s,%d,%zu,%.3e,%.3e,%.3e,%.1e,%.6f,%.6f,%.0f,%.2f,%d,%s\n", body, model, seg, n,
                std::abs(w.F.x() - ref.x()) / std::abs(ref.x()), std::abs(w.F.z() - ref.z()) / std::abs(ref.z()),
                (w.F - ref).norm() / ref.norm(), ref_err / ref.norm(), w.F.x(), w.F.z(), ns, ns / double(n),
                bench::kRuns, mach.c_str());
    std::fflush(stdout);
  };
  const double R = 0.02, D = 0.0254, L = 0.1;
  const Matrix3d tilt =
      (Eigen::AngleAxisd(0.4, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.5, Vector3d::UnitX())).toRotationMatrix();
  const Matrix3d yaw30 = Eigen::AngleAxisd(kPi / 6, Vector3d::UnitZ()).toRotationMatrix();
  for (const auto& m : models) {
    for (double d : {0.0, 0.05}) {
      Vector3d e;
      const Vector3d ref = reference_sphere_force(m.law, R, d, v, {}, &e);
      Pose X;
      X.p_WB = Vector3d(0, 0, -d);
      for (int seg = 16; seg <= 512; seg *= 2)
        row(d == 0 ? "sphere-half" : "sphere-deep", m.name, seg, primitives::sphere(R, seg, seg / 2 + 1), m.law, X, ref,
            e.norm());
    }
    {
      const Vector3d size(0.03, 0.1, 0.02);
      const Vector3d ref = box_force(m.law, size, yaw30, 0.05, v);
      Pose X;
      X.R_WB = yaw30;
      X.p_WB = Vector3d(0, 0, -0.05);
      for (int cells = 1; cells <= 64; cells *= 4)
        row("box", m.name, cells, primitives::box(size.x(), size.y(), size.z(), size.y() / cells), m.law, X, ref, 0.0);
    }
    {
      Vector3d e;
      const Vector3d ref = reference_cylinder_force(m.law, D, L, tilt * Vector3d::UnitY(), 0.05, v, {}, &e);
      Pose X;
      X.R_WB = tilt;
      X.p_WB = Vector3d(0, 0, -0.05);
      for (int seg = 16; seg <= 512; seg *= 2) {
        const std::string path = dir + "/grft_bench_cylinder_" + std::to_string(seg) + ".stl";
        write_stl(primitives::cylinder(D, L, seg, std::max(1, seg / 8)), path);
        const TriMesh mesh = mesh::load_mesh(path);
        row("stl-cylinder", m.name, seg, mesh, m.law, X, ref, e.norm());
      }
    }
  }
  return 0;
}
