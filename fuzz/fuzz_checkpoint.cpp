// Fuzz target: the DEM restart-file reader. The first byte chooses whether the target repairs
// the trailing FNV-1a hash after mutation (so the fuzzer reaches the value checks behind it).
// Any grft::Error is a correct refusal; a crash, a sanitizer report, another exception, or an
// accepted world with a non-finite or impossible state is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "grft/dem/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  if ((data[0] & 1) && bytes.size() >= 16) {
    const std::uint64_t h = grft::dem::fnv1a64(bytes.data(), bytes.size() - 8);
    std::memcpy(&bytes[bytes.size() - 8], &h, 8);
  }
  try {
    grft::dem::BedInfo info;
    grft::dem::World w = grft::dem::parse_checkpoint(bytes, "fuzz.grftdem", info, 1);
    const auto& g = w.grains();
    for (std::size_t i = 0; i < g.size(); ++i)
      if (!std::isfinite(g.x[i]) || !(g.r[i] > 0) || !(g.m[i] > 0)) std::abort();
    if (g.size() <= 64) w.step(20);  // may stop with a SimulationError: a refusal, not a bug
  } catch (const grft::Error&) {
  }
  return 0;
}
