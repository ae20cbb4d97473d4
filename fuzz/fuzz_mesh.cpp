// Fuzz target: 3D mesh files through the library's loading path (CGAL readers, soup repair,
// checks). The first byte picks the format; the rest is the file.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "grft/error.hpp"
#include "grft/evaluator.hpp"
#include "grft/mesh/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* ext[] = {"off", "stl", "obj", "ply"};
  const std::string path = "/tmp/grft_fuzz_" + std::to_string(::getpid()) + "." + ext[data[0] % 4];
  {
    std::ofstream o(path, std::ios::binary);
    o.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const grft::TriMesh m = grft::mesh::load_mesh(path);
    const grft::Evaluator ev(std::make_shared<const grft::Surface>(m), grft::Rft3D());
    auto ws = ev.make_workspace();
    grft::Twist v;
    v.v_WB.x() = 0.1;
    (void)ev.evaluate(grft::Pose{}, v, {}, ws);
  } catch (const grft::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
