#pragma once
// Exception hierarchy of octometric. Library code throws; only apps/ turn an exception
// into an exit code (see exit_code()).
#include <stdexcept>
#include <string>

namespace octometric {

/// Root of every error the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An option value out of range or inconsistent with another option.
class BadOption : public Error {
 public:
  using Error::Error;
};

/// An input file that cannot be read or does not describe a usable surface.
/// The message names the file and, where it can, the line or byte offset.
class BadInput : public Error {
 public:
  using Error::Error;
};

/// A computation that failed numerically (non-SPD metric, solver divergence).
class NumericalFailure : public Error {
 public:
  using Error::Error;
};

/// A run that would exceed a budget (leaf count, memory) and stopped before doing so.
class ResourceLimit : public Error {
 public:
  using Error::Error;
};

/// Broken internal invariant (see OM_ASSERT): a bug, not a user error.
class InternalError : public Error {
 public:
  using Error::Error;
};

/// Process exit codes of the command-line tool, documented in `octometric --help`.
enum class ExitCode : int {
  success = 0,
  other = 1,
  bad_option = 2,
  bad_input = 3,
  resource_limit = 4,
};

}  // namespace octometric
