#include "planner/attachment_rates.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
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

AttachmentRates AttachmentRates::parse(std::string_view text) {
  if (text == "experimental") return experimental();
  if (text == "case1") return testCase(1);
  if (text == "case2") return testCase(2);
  if (text == "case3") return testCase(3);
  const auto bad = [&](const std::string& why) {
    return Error(
        fmt::format("--rates \"{}\": {}; expected experimental, case1, case2, case3 or "
                    "three positive seconds E1,E2,E3 (e.g. 4.5,4,3.5)",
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
