#include "planner/attachment_rates.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarmbuild {

AttachmentRates AttachmentRates::experimental() {
  return {"experimental", {4.4, 3.7, 3.5}};  // placeholders, see the header
}

AttachmentRates AttachmentRates::testCase(int n) {
  AttachmentRates r{fmt::format("case{}", n), {1.0, 1.0, 1.0}};
  r.expected[static_cast<std::size_t>(n - 1)] = 100.0;
  return r;
}

AttachmentRates AttachmentRates::readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("--rates {}: cannot open the rates file", path));
  std::stringstream bytes;
  bytes << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(bytes.str());
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's text starts "[json.exception.parse_error.101] parse error at line L, ...".
    const std::string what = e.what();
    const std::size_t cut = what.find("] ");
    throw Error(fmt::format("--rates {}: not a rates file: {}", path,
                            cut == std::string::npos ? what : what.substr(cut + 2)));
  }
  if (!j.is_object()) {
    throw Error(fmt::format("--rates {}: expected a JSON object with keys E1, E2, E3", path));
  }
  AttachmentRates r{path, {}};
  for (int k = 1; k <= 3; ++k) {
    const std::string key = fmt::format("E{}", k);
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number() || !(it->get<double>() > 0) ||
        !std::isfinite(it->get<double>())) {
      throw Error(
          fmt::format("--rates {}: key \"{}\" {}; expected a positive finite number of seconds",
                      path, key, it == j.end() ? "is missing" : "is " + it->dump()));
    }
    r.expected[static_cast<std::size_t>(k - 1)] = it->get<double>();
  }
  return r;
}

AttachmentRates AttachmentRates::parse(std::string_view text) {
  if (text.size() > 5 && text.substr(text.size() - 5) == ".json") {
    return readFile(std::string(text));
  }
  if (text == "experimental") return experimental();
  if (text == "case1") return testCase(1);
  if (text == "case2") return testCase(2);
  if (text == "case3") return testCase(3);
  const auto bad = [&](const std::string& why) {
    return Error(
        fmt::format("--rates \"{}\": {}; expected experimental, case1, case2, case3, "
                    "three positive seconds E1,E2,E3 (e.g. 4.5,4,3.5) or a FILE.json",
                    text, why));
  };
  AttachmentRates r{"custom", {}};
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((k < 2) != (comma != std::string_view::npos)) throw bad("not three comma-separated values");
    const std::string_view field = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    double value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
      throw bad(fmt::format("\"{}\" is not a number", field));
    }
    if (!(value > 0) || !std::isfinite(value)) {
      throw bad(fmt::format("E{} = {} is not a positive finite time", k + 1, field));
    }
    r.expected[static_cast<std::size_t>(k)] = value;
    start = comma + 1;
  }
  return r;
}

Arrival drawArrival(std::span<const int> configurations, const AttachmentRates& rates, Rng& rng) {
  SWARMBUILD_DEMAND(!configurations.empty(), "an arrival needs at least one promoted site");
  double total = 0;
  std::vector<double> cumulative;
  cumulative.reserve(configurations.size());
  for (const int k : configurations) {
    total += rates.rate(k);
    cumulative.push_back(total);
  }
  Arrival a;
  a.delay = rng.exponential(total);
  const double pick = rng.uniform01() * total;
  a.site = configurations.size() - 1;
  for (std::size_t i = 0; i < cumulative.size(); ++i) {
    if (pick < cumulative[i]) {
      a.site = i;
      break;
    }
  }
  return a;
}

}  // namespace swarmbuild
