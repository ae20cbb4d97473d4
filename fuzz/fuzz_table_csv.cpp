// Fuzz target: the plate-table CSV parser. Any grft::Error is a correct refusal; anything else
// (a crash, another exception, a sanitizer report, an accepted table with bad values) is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "grft/error.hpp"
#include "grft/media/plate_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const grft::PlateTable t = grft::PlateTable::parse_csv(text, "fuzz.csv");
    // An accepted table evaluates to finite numbers everywhere and round-trips.
    for (int i = 0; i <= 64; ++i) {
      const double a = 3.141592653589793 * i / 64;
      if (!std::isfinite(t.sigma(a)) || !std::isfinite(t.tau(a))) std::abort();
    }
    if (grft::PlateTable::parse_csv(t.to_csv()).to_csv() != t.to_csv()) std::abort();
  } catch (const grft::Error&) {
  }
  return 0;
}
