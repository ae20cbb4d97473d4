#pragma once
/// \file error.hpp
/// Exceptions thrown by grft. The library never prints and never aborts: it reports, the
/// program decides. Every message says what was wrong and what was expected.
#include <stdexcept>
#include <string>

namespace grft {

/// Base of every exception grft throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Caller input is malformed or out of range (a bad file, a negative size, a NaN).
class InputError : public Error {
 public:
  using Error::Error;
};

/// A model was asked for a value where it is not valid (for example the wedge model at an
/// angle where one of its denominators vanishes for the given parameters).
class DomainError : public Error {
 public:
  using Error::Error;
};

/// A numerical routine (GSL) failed.
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// Throws InputError(what) unless `cond`. For caller input, always on.
inline void require(bool cond, const std::string& what) {
  if (!cond) throw InputError(what);
}

/// Throws InputError unless x is finite and (strictly) positive; `name` names the parameter.
void require_positive(double x, const char* name);
/// Throws InputError unless x is finite and >= 0.
void require_non_negative(double x, const char* name);
/// Throws InputError unless x is finite.
void require_finite(double x, const char* name);

}  // namespace grft
