#include "world/view/view_config.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

namespace swarmbuild {

namespace {

// Parses a finite number, the whole of `text`.
std::optional<double> number(std::string_view text) {
  double v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

ViewPreset parseViewPreset(std::string_view name) {
  if (name == "iso") return ViewPreset::kIso;
  if (name == "top") return ViewPreset::kTop;
  if (name == "front") return ViewPreset::kFront;
  if (name == "side") return ViewPreset::kSide;
  throw Error(fmt::format("--view {}: expected iso, top, front or side", name));
}

std::string_view toString(ViewPreset view) {
  switch (view) {
    case ViewPreset::kIso:
      return "iso";
    case ViewPreset::kTop:
      return "top";
    case ViewPreset::kFront:
      return "front";
    case ViewPreset::kSide:
      return "side";
  }
  return "iso";
}

bool ViewConfig::parseOnOff(std::string_view flag, std::string_view value) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw Error(fmt::format("--{} {}: expected on or off", flag, value));
}

std::array<int, 2> ViewConfig::pixels() const {
  const std::size_t x = size.find('x');
  const auto bad = [this] {
    return Error(fmt::format("--size {}: expected WIDTHxHEIGHT in pixels, each 16 to 8192", size));
  };
  if (x == std::string::npos) throw bad();
  const std::optional<double> w = number(std::string_view(size).substr(0, x));
  const std::optional<double> h = number(std::string_view(size).substr(x + 1));
  if (!w || !h || *w != std::floor(*w) || *h != std::floor(*h) || *w < 16 || *w > 8192 || *h < 16 ||
      *h > 8192) {
    throw bad();
  }
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

void ViewConfig::validate() const {
  validateFields(*this);
  pixels();
  if (camera.empty()) return;
  std::vector<std::string_view> parts;
  std::string_view rest = camera;
  while (true) {
    const std::size_t comma = rest.find(',');
    parts.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  const auto bad = [this](std::string_view why) {
    return Error(fmt::format("--camera {}: expected AZIMUTH,ELEVATION,DISTANCE ({})", camera, why));
  };
  if (parts.size() != 3) throw bad("three numbers");
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> n = number(parts[i]);
    if (!n) throw bad(fmt::format("\"{}\" is not a number", parts[i]));
    v[i] = *n;
  }
  if (v[1] < -90 || v[1] > 90) throw bad("the elevation is from -90 to 90 degrees");
  if (!(v[2] > 0)) throw bad("the distance is a positive number of cells");
}

}  // namespace swarmbuild
