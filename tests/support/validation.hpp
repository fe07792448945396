#pragma once
// What a config's field checks say of it: the error text of validateFields, or "no error".
#include "maps/error.hpp"
#include "planner/config_fields.hpp"

#include <string>

namespace swarmbuild::support {

template <class Config>
std::string validationError(const Config& config) {
  try {
    validateFields(config);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace swarmbuild::support
