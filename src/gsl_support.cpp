#include "gsl_support.hpp"

#include <gsl/gsl_errno.h>

#include <mutex>

#include "grft/error.hpp"

namespace grft::detail {

void gsl_quiet() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

void gsl_check(int status, const std::string& what) {
  if (status != GSL_SUCCESS) throw NumericalError(what + ": " + gsl_strerror(status));
}

}  // namespace grft::detail
