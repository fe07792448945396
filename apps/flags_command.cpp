#include "apps/flags_command.hpp"

#include "apps/config_flags.hpp"
#include "maps/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace swarmbuild {

namespace {

using Json = nlohmann::ordered_json;

// A bound as JSON: null where it is infinite (JSON has no infinity).
Json bound(double v) { return std::isinf(v) ? Json(nullptr) : Json(v); }

Json flagJson(const CLI::Option& option) {
  Json flag;
  const std::string name = option.get_lnames().empty() ? option.get_name() : option.get_lnames()[0];
  flag["name"] = name;
  flag["flag"] = "--" + name;
  flag["short"] = option.get_snames().empty() ? Json(nullptr) : Json("-" + option.get_snames()[0]);
  const auto spec = flagSpecs().find(&option);
  const bool takesValue = option.get_expected_max() != 0;
  const std::string type = spec != flagSpecs().end() ? spec->second.type
                           : takesValue              ? "text"
                                                     : "switch";
  flag["type"] = type;
  flag["default"] = option.get_default_str();
  flag["help"] = option.get_description();
  flag["repeatable"] = option.get_expected_max() > 1;
  flag["from_field_list"] = spec != flagSpecs().end();
  if (spec != flagSpecs().end() && spec->second.check) {
    const FieldCheck& c = *spec->second.check;
    flag["min"] = bound(c.min);
    flag["max"] = bound(c.max);
    flag["min_open"] = c.minOpen;
    flag["max_open"] = c.maxOpen;
    flag["also_accepted"] = c.alsoAccepted ? Json(*c.alsoAccepted) : Json(nullptr);
    flag["expected"] = c.expected;
  }
  return flag;
}

}  // namespace

int runFlags(const CLI::App& app, const std::string& command, const bool json) {
  const CLI::App* cmd = nullptr;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == command) cmd = sub;
    if (sub->get_name() != "flags") names.push_back(sub->get_name());
  }
  if (cmd == nullptr || command == "flags") {
    throw Error(fmt::format("flags {}: unknown command: expected one of {}", command,
                            fmt::join(names, ", ")));
  }
  Json flags = Json::array();
  for (const CLI::Option* option : cmd->get_options()) {
    if (option->get_positional() || option->get_lnames().empty()) continue;
    if (option->get_lnames()[0] == "help") continue;
    flags.push_back(flagJson(*option));
  }
  if (json) {
    fmt::print("{}\n", Json{{"command", command}, {"flags", flags}}.dump(2));
    return 0;
  }
  for (const Json& f : flags) {
    const std::string range = f.contains("expected") ? f["expected"].get<std::string>() : "";
    fmt::print("{:<24} {:<7} {:<14} {}\n", f["flag"].get<std::string>(),
               f["type"].get<std::string>(), f["default"].get<std::string>(), range);
  }
  return 0;
}

}  // namespace swarmbuild
