#pragma once

// The command line and summary.json of a config, both from its field list
// (planner/config_fields.hpp): addFlags() adds one flag per field, with its help and default;
// fieldsJson() writes one key per field.

#include "planner/config_fields.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace swarmbuild {

/// A flag's short form, where it has one.
inline std::string flagSpelling(std::string_view name) {
  static const std::map<std::string_view, std::string_view> kShort = {
      {"samples", "-S"}, {"sites", "-N"}, {"robots", "-R"}, {"quiet", "-q"}};
  std::string flag = "--" + std::string(name);
  if (const auto it = kShort.find(name); it != kShort.end()) flag += "," + std::string(it->second);
  return flag;
}

/// Reads a whole unsigned number (a seed): no sign, no fraction, no overflow. Throws
/// CLI::ValidationError naming the flag and the value otherwise.
inline uint64_t parseUnsigned(std::string_view flag, const std::string& text) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw CLI::ValidationError(fmt::format("{} {}: expected a whole number from 0 to {}", flag,
                                           text, std::numeric_limits<uint64_t>::max()));
  }
  return value;
}

/// What a flag made from a field accepts, for `swarmbuild flags COMMAND --json`: its value's
/// type ("int", "uint", "float", "switch", "choice", "text") and, for a number, its check.
struct FlagSpec {
  std::string type;
  std::optional<FieldCheck> check;
};

/// The specs of every flag made by addFlags() in this process, by option. Filled while the
/// command line is built (one thread), read afterwards.
inline std::map<const CLI::Option*, FlagSpec>& flagSpecs() {
  static std::map<const CLI::Option*, FlagSpec> specs;
  return specs;
}

/// Visits a config's fields and adds one CLI11 option per field to `cmd`, bound to the field.
class FlagAdder {
 public:
  explicit FlagAdder(CLI::App& cmd) : cmd_(&cmd) {}

  template <class T>
  void field(std::string_view name, T& value, std::string_view help, const FieldCheck& check) {
    CLI::Option* option = nullptr;
    if constexpr (std::is_same_v<T, uint64_t>) {
      const std::string flag = "--" + std::string(name);
      option = cmd_->add_option_function<std::string>(
                       flagSpelling(name),
                       [&value, flag](const std::string& v) { value = parseUnsigned(flag, v); },
                       std::string(help))
                   ->type_name("UINT")
                   ->default_str(std::to_string(value));
    } else {
      option =
          cmd_->add_option(flagSpelling(name), value, std::string(help))->capture_default_str();
    }
    const char* type = std::is_same_v<T, bool>       ? "switch"
                       : std::is_same_v<T, uint64_t> ? "uint"
                       : std::is_integral_v<T>       ? "int"
                                                     : "float";
    flagSpecs()[option] = FlagSpec{type, check};
  }
  // A switch: `--name` sets it, `--name=false` clears one that is on by default.
  void field(std::string_view name, bool& value, std::string_view help) {
    CLI::Option* option = cmd_->add_flag(
        flagSpelling(name), value,
        std::string(help) + (value ? " (on; --" + std::string(name) + "=false: off)" : ""));
    flagSpecs()[option] = FlagSpec{"switch", std::nullopt};
  }
  template <class T>
  void choice(std::string_view name, T& value, std::string_view help, const FieldChoice<T>& c) {
    CLI::Option* option =
        cmd_->add_option_function<std::string>(
                flagSpelling(name),
                [&value, parse = c.parse](const std::string& v) { value = parse(v); },
                std::string(help))
            ->default_str(c.show(value));
    flagSpecs()[option] = FlagSpec{"choice", std::nullopt};
  }
  void text(std::string_view name, std::string& value, std::string_view help) {
    CLI::Option* option =
        cmd_->add_option(flagSpelling(name), value, std::string(help))->capture_default_str();
    flagSpecs()[option] = FlagSpec{"text", std::nullopt};
  }

 private:
  CLI::App* cmd_;
};

/// Adds `config`'s flags to `cmd`; the options write into `config`, which must outlive parsing.
template <class Config>
void addFlags(CLI::App& cmd, Config& config) {
  FlagAdder v(cmd);
  Config::visitFields(config, v);
}

/// Visits a config's fields and writes each as "name_with_underscores": value.
class JsonFieldWriter {
 public:
  explicit JsonFieldWriter(nlohmann::ordered_json& out) : out_(&out) {}

  template <class T, class... Rest>
  void field(std::string_view name, const T& value, std::string_view, const Rest&...) {
    (*out_)[key(name)] = value;
  }
  template <class T>
  void choice(std::string_view name, const T& value, std::string_view, const FieldChoice<T>& c) {
    (*out_)[key(name)] = c.show(value);
  }
  void text(std::string_view name, const std::string& value, std::string_view) {
    (*out_)[key(name)] = value;
  }

 private:
  static std::string key(std::string_view name) {
    std::string k(name);
    for (char& ch : k) ch = ch == '-' ? '_' : ch;
    return k;
  }
  nlohmann::ordered_json* out_;
};

/// `config`'s fields as a JSON object (summary.json's parameters).
template <class Config>
nlohmann::ordered_json fieldsJson(const Config& config) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  JsonFieldWriter v(out);
  Config::visitFields(config, v);
  return out;
}

}  // namespace swarmbuild
