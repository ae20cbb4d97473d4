#include "grft/error.hpp"

#include <cmath>
#include <sstream>

namespace grft {
namespace {
std::string describe(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}
}  // namespace

void require_finite(double x, const char* name) {
  if (!std::isfinite(x))
    throw InputError(std::string(name) + " must be a finite number, got " + describe(x));
}

void require_positive(double x, const char* name) {
  require_finite(x, name);
  if (!(x > 0.0)) throw InputError(std::string(name) + " must be > 0, got " + describe(x));
}

void require_non_negative(double x, const char* name) {
  require_finite(x, name);
  if (!(x >= 0.0)) throw InputError(std::string(name) + " must be >= 0, got " + describe(x));
}

}  // namespace grft
