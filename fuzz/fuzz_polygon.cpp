// Fuzz target: 2D polygon files, through the library's reading and CGAL checking path, then the
// 2D engine on what was accepted.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "grft/error.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/mesh/polygon_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const grft::CrossSection cs =
        grft::mesh::checked_polygon(grft::mesh::parse_polygon_text(text, "fuzz.txt"), "fuzz.txt");
    const grft::Wrench2D w = grft::integrate(grft::Li2013(), cs.discretise(16), grft::Placement2D{0.05, 0.1});
    (void)w;  // enormous coordinates may overflow to inf; the engine must not crash
  } catch (const grft::Error&) {
  }
  return 0;
}
