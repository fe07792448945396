#pragma once
// What a config's field checks say of it: the error text of validateFields, or "no error";
// and the same for a default config with one field, named as its flag, set to a value.
#include "maps/error.hpp"
#include "planner/config_fields.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <type_traits>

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

/// Sets the numeric field named `name` (its flag without "--") to `value`.
class FieldSetter {
 public:
  FieldSetter(std::string_view name, double value) : name_(name), value_(value) {}
  template <class T, class... Rest>
  void field(std::string_view name, T& member, std::string_view, const Rest&...) {
    if constexpr (std::is_arithmetic_v<T>) {
      if (name == name_) {
        member = static_cast<T>(value_);
        found_ = true;
      }
    }
  }
  template <class... Rest>
  void choice(const Rest&...) {}
  template <class... Rest>
  void text(const Rest&...) {}
  bool found() const { return found_; }

 private:
  std::string_view name_;
  double value_;
  bool found_ = false;
};

/// The error a default Config gives with its field `name` set to `value` ("no error" if none).
template <class Config>
std::string refusal(std::string_view name, double value) {
  Config config;
  FieldSetter setter(name, value);
  Config::visitFields(config, setter);
  EXPECT_TRUE(setter.found()) << "no numeric field --" << name;
  return validationError(config);
}

}  // namespace swarmbuild::support
