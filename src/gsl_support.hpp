#pragma once
// Private: GSL error handling. GSL's default handler aborts the program; grft switches it off
// once and turns status codes into grft::NumericalError.
#include <string>

namespace grft::detail {
/// Turns GSL's abort-on-error handler off (idempotent, thread-safe).
void gsl_quiet();
/// Throws NumericalError("<what>: <gsl message>") if status != GSL_SUCCESS.
void gsl_check(int status, const std::string& what);
}  // namespace grft::detail
