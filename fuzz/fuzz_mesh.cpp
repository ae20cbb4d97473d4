// Fuzz target: 3D mesh files through the library's loading path (grft's STL, OBJ and OFF
// readers, CGAL's PLY reader, the diagnosis and the repairs). The first byte picks the format
// (its low 2 bits) and the repairs (its upper bits: --repair, --open-surface, --light,
// --fill-holes, --union, --split-non-manifold); the rest is the file. The report is rendered
// both ways, accepted or refused.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/mesh/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* ext[] = {"off", "stl", "obj", "ply"};
  const std::string path = "/tmp/grft_fuzz_" + std::to_string(::getpid()) + "." + ext[data[0] % 4];
  {
    std::ofstream o(path, std::ios::binary);
    o.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  grft::mesh::MeshLoadOptions o;
  const std::uint8_t bits = data[0];
  o.repair = bits & 4;
  o.open_surface = bits & 8;
  o.check_intersections = !(bits & 16);
  o.fill_holes = (bits & 32) ? 0.3 : 0.0;
  o.union_overlaps = bits & 64;
  o.split_non_manifold = bits & 128;
  try {
    grft::mesh::MeshReport rep;
    const grft::TriMesh m = grft::mesh::load_mesh(path, o, &rep);
    (void)rep.summary();
    (void)rep.json();
    grft::SurfaceOptions so;
    so.allow_open = rep.open_surface;
    const grft::Evaluator ev(std::make_shared<const grft::Surface>(m, so), grft::Rft3D());
    auto ws = ev.make_workspace();
    grft::Twist v;
    v.v_WB.x() = 0.1;
    (void)ev.evaluate(grft::Pose{}, v, {}, ws);
  } catch (const grft::mesh::MeshError& e) {
    (void)e.report().summary();
    (void)e.report().json();
  } catch (const grft::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
