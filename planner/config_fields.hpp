#pragma once

// One field list per configuration (Drake's Serialize(Archive*) is the model). A config struct
// lists each of its parameters once, in
//
//   template <class Self, class Visitor>
//   static void visitFields(Self& self, Visitor& v) {
//     v.field("trip-time", self.tripSeconds, "Mean seconds between a robot's visits",
//             checks::kPositiveSeconds);
//     ...
//   }
//
// and everything else comes from that list: the command-line flags with their help and
// defaults (apps/config_flags.hpp), the range checks with their error texts (validateFields
// below), the parameters in summary.json (apps/config_flags.hpp), and the names a sweep may
// vary. `Self` is the struct, const or not; a visitor gets a reference to each member.
//
// A field's name is its flag without the leading "--" and, with '-' read as '_', its key in
// summary.json.

#include "maps/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace swarmbuild {

/// What a numeric field accepts, and the words of the error that refuses anything else:
/// "--NAME VALUE: expected EXPECTED". Bounds are inclusive unless marked open; NaN is never
/// accepted, infinities only where a bound is infinite.
struct FieldCheck {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minOpen = false;
  bool maxOpen = false;
  std::optional<double> alsoAccepted;  ///< One value outside the range that means "automatic".
  std::string expected;

  bool accepts(double v) const {
    if (alsoAccepted && v == *alsoAccepted) return true;
    if (std::isnan(v)) return false;
    if (std::isinf(v) && !std::isinf(v > 0 ? max : min)) return false;
    if (minOpen ? !(v > min) : !(v >= min)) return false;
    if (maxOpen ? !(v < max) : !(v <= max)) return false;
    return true;
  }
};

namespace checks {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline const FieldCheck kPositiveSeconds{0, kInf, true, true, {}, "a positive number of seconds"};
inline const FieldCheck kSecondsAtLeastZero{0, kInf, false, true, {}, "seconds >= 0"};
inline const FieldCheck kProbability{0, 1, false, true, {}, "a probability in [0, 1)"};
inline const FieldCheck kAnySeconds{-kInf, kInf, true, true, {}, "a finite number of seconds"};
inline const FieldCheck kPositive{0, kInf, true, true, {}, "a finite number > 0"};
inline const FieldCheck kSeed{0, 18446744073709551615.0, false, false, {}, "a whole number"};
inline const FieldCheck kIdleSeconds{0, kInf, false, true, {}, "a number of seconds >= 0"};
inline const FieldCheck kFailureRate{0, kInf, false, true, {}, "failures per robot-hour >= 0"};
/// Whole numbers from `lo` to `hi`, "LO to HI" unless `expected` says otherwise.
inline FieldCheck between(double lo, double hi, std::string expected) {
  return {lo, hi, false, false, {}, std::move(expected)};
}
/// At least `lo` (a count or a number of cells).
inline FieldCheck atLeast(double lo, std::string expected) {
  return {lo, kInf, false, true, {}, std::move(expected)};
}
}  // namespace checks

/// A field whose value is one of a few names (an enum, a controller): how to read and write it.
template <class T>
struct FieldChoice {
  /// Parses a flag value; throws Error naming the flag, the value and the names accepted.
  std::function<T(std::string_view)> parse;
  std::function<std::string(const T&)> show;
};

/// Visits every field and throws Error for the first value its check refuses.
class FieldValidator {
 public:
  template <class T>
  void field(std::string_view name, const T& value, std::string_view /*help*/,
             const FieldCheck& check) {
    if constexpr (std::is_same_v<T, bool>) {
      return;
    } else {
      if (!check.accepts(static_cast<double>(value))) {
        throw Error(fmt::format("--{} {}: expected {}", name, value, check.expected));
      }
    }
  }
  void field(std::string_view, const bool&, std::string_view) {}
  template <class T>
  void choice(std::string_view name, const T& value, std::string_view /*help*/,
              const FieldChoice<T>& c) {
    c.parse(c.show(value));  // throws, naming the flag, for a value no flag could give
    (void)name;
  }
  void text(std::string_view, const std::string&, std::string_view) {}
};

/// Throws Error, naming the flag, for the first field of `config` out of range.
template <class Config>
void validateFields(const Config& config) {
  FieldValidator v;
  Config::visitFields(config, v);
}

/// The names of `Config`'s fields, in list order (the flags without "--").
class FieldNames {
 public:
  template <class T, class... Rest>
  void field(std::string_view name, const T&, std::string_view, const Rest&...) {
    names.emplace_back(name);
  }
  template <class T>
  void choice(std::string_view name, const T&, std::string_view, const FieldChoice<T>&) {
    names.emplace_back(name);
  }
  void text(std::string_view name, const std::string&, std::string_view) {
    names.emplace_back(name);
  }
  std::vector<std::string> names;
};

template <class Config>
std::vector<std::string> fieldNames() {
  const Config config{};
  FieldNames v;
  Config::visitFields(config, v);
  return v.names;
}

}  // namespace swarmbuild
