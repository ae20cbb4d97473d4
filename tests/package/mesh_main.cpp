// Built against an installed grft with find_package(grft COMPONENTS mesh): a tetrahedron
// written as OFF and read back through CGAL's checks, its volume against 1/6.
#include <grft/mesh/mesh_io.hpp>
#include <grft/io.hpp>

#include <cmath>

int main() {
  const std::string path = "tet.off";
  grft::write_file_atomic(path, [](std::ostream& o) {
    o << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  });
  const grft::TriMesh m = grft::mesh::load_mesh(path);
  return std::abs(m.volume() - 1.0 / 6.0) < 1e-12 ? 0 : 1;
}
