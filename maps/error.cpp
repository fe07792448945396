#include "maps/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace swarmbuild {

void demandFailed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "swarmbuild: internal invariant failed: %s (%s:%d): %s\n", condition, file,
               line, message.c_str());
  std::abort();
}

}  // namespace swarmbuild
