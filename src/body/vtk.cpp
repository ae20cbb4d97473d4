#include "grft/body/vtk.hpp"

#include <ostream>
#include <vector>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

namespace {
// Array positions in input order (the mesh's faces without the dropped ones), as the
// workspace's per-element forces are: cell k is the element at array position at[k].
std::vector<std::size_t> input_order(const Surface& S) {
  std::vector<std::size_t> at(S.size());
  for (std::size_t i = 0; i < S.size(); ++i) at[S.input_index(i)] = i;
  return at;
}
}  // namespace

void write_vtk(const std::string& path, const Evaluator& ev, const Pose& X, const Evaluator::Workspace& ws,
               double surface_z) {
  require(ws.stores_elements(), "write_vtk needs a workspace that stores per-element forces (make_workspace(true))");
  const Surface& S = ev.surface();
  const std::size_t n = S.size();
  const std::vector<std::size_t> at = input_order(S);
  write_file_atomic(path, [&](std::ostream& o) {
    o.precision(9);
    o << "# vtk DataFile Version 3.0\ngrft surface forces\nASCII\nDATASET POLYDATA\nPOINTS " << 3 * n << " double\n";
    for (std::size_t e = 0; e < n; ++e)
      for (int k = 0; k < 3; ++k) {
        double x, y, z;
        S.vertex(at[e], k, x, y, z);
        const Eigen::Vector3d p = X.R_WB * Eigen::Vector3d(x, y, z) + X.p_WB;
        o << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
    o << "POLYGONS " << n << ' ' << 4 * n << '\n';
    for (std::size_t i = 0; i < n; ++i) o << "3 " << 3 * i << ' ' << 3 * i + 1 << ' ' << 3 * i + 2 << '\n';
    o << "CELL_DATA " << n << "\nVECTORS force double\n";
    for (std::size_t i = 0; i < n; ++i) o << ws.fx()[i] << ' ' << ws.fy()[i] << ' ' << ws.fz()[i] << '\n';
    o << "VECTORS stress double\n";
    for (std::size_t i = 0; i < n; ++i) {
      const double a = S.area()[at[i]];
      o << ws.fx()[i] / a << ' ' << ws.fy()[i] / a << ' ' << ws.fz()[i] / a << '\n';
    }
    o << "NORMALS normal double\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d nn = X.R_WB * Eigen::Vector3d(S.nx()[at[i]], S.ny()[at[i]], S.nz()[at[i]]);
      o << nn.x() << ' ' << nn.y() << ' ' << nn.z() << '\n';
    }
    o << "SCALARS depth double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d c = X.R_WB * Eigen::Vector3d(S.cx()[at[i]], S.cy()[at[i]], S.cz()[at[i]]) + X.p_WB;
      o << surface_z - c.z() << '\n';
    }
    o << "SCALARS active int 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < n; ++i)
      o << ((ws.fx()[i] != 0.0 || ws.fy()[i] != 0.0 || ws.fz()[i] != 0.0) ? 1 : 0) << '\n';
  });
}

void write_elements_csv(const std::string& path, const Evaluator& ev, const Pose& X, const Evaluator::Workspace& ws,
                        double surface_z) {
  require(ws.stores_elements(),
          "write_elements_csv needs a workspace that stores per-element forces (make_workspace(true))");
  const Surface& S = ev.surface();
  const std::size_t n = S.size();
  const std::vector<std::size_t> at = input_order(S);
  write_file_atomic(path, [&](std::ostream& o) {
    o.precision(12);
    o << "# grft force: per-element forces of the 3D body at its pose (world frame, m, N); depth below the surface "
         "z = "
      << surface_z << " at the centroid; active: the element carried force\n";
    o << "element,cx_m,cy_m,cz_m,nx,ny,nz,area_m2,depth_m,active,Fx_N,Fy_N,Fz_N\n";
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t e = at[i];
      const Eigen::Vector3d c = X.R_WB * Eigen::Vector3d(S.cx()[e], S.cy()[e], S.cz()[e]) + X.p_WB;
      const Eigen::Vector3d nn = X.R_WB * Eigen::Vector3d(S.nx()[e], S.ny()[e], S.nz()[e]);
      const bool active = ws.fx()[i] != 0.0 || ws.fy()[i] != 0.0 || ws.fz()[i] != 0.0;
      o << i << ',' << c.x() << ',' << c.y() << ',' << c.z() << ',' << nn.x() << ',' << nn.y() << ',' << nn.z() << ','
        << S.area()[e] << ',' << surface_z - c.z() << ',' << (active ? 1 : 0) << ',' << ws.fx()[i] << ',' << ws.fy()[i]
        << ',' << ws.fz()[i] << '\n';
    }
  });
}

}  // namespace grft
