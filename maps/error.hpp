#pragma once

#include <stdexcept>
#include <string>

namespace swarmbuild {

/// The one error type for bad user input: shape maps, flags, configuration, messages.
/// Its text names what was wrong and where (file, line, value, what was expected). The
/// command-line program prints it as one line on stderr and exits with code 2.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Aborts the process with a message: for invariants that must never fail, whatever the
/// input (Drake's DEMAND). Not for user errors, which throw Error.
[[noreturn]] void demandFailed(const char* condition, const char* file, int line,
                               const std::string& message);

}  // namespace swarmbuild

/// Always-on invariant check (also in Release builds).
#define SWARMBUILD_DEMAND(condition, message)                                                \
  do {                                                                                       \
    if (!(condition)) ::swarmbuild::demandFailed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
