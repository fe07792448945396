#include "maps/builtin_shapes.hpp"

#include "maps/shape_io.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace swarmbuild {
namespace detail {
struct EmbeddedFile {
  std::string_view name;
  std::string_view text;
};
extern const EmbeddedFile kBuiltinShapeFiles[];
extern const std::size_t kBuiltinShapeFileCount;
}  // namespace detail

namespace {

// The text after "# description:" on its own comment line, trimmed.
std::string_view descriptionOf(std::string_view text) {
  constexpr std::string_view kKey = "# description:";
  const std::size_t at = text.find(kKey);
  if (at == std::string_view::npos) return {};
  std::string_view rest = text.substr(at + kKey.size());
  rest = rest.substr(0, rest.find('\n'));
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r')) rest.remove_suffix(1);
  return rest;
}

const std::vector<BuiltinShape>& table() {
  static const std::vector<BuiltinShape> shapes = [] {
    std::vector<BuiltinShape> out;
    for (std::size_t i = 0; i < detail::kBuiltinShapeFileCount; ++i) {
      const auto& file = detail::kBuiltinShapeFiles[i];
      out.push_back({file.name, descriptionOf(file.text), file.text});
    }
    std::sort(out.begin(), out.end(),
              [](const BuiltinShape& a, const BuiltinShape& b) { return a.name < b.name; });
    return out;
  }();
  return shapes;
}

}  // namespace

std::span<const BuiltinShape> builtinShapes() { return table(); }

const BuiltinShape* findBuiltinShape(std::string_view name) {
  for (const BuiltinShape& s : table()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

ShapeMap loadBuiltinShape(const BuiltinShape& shape) {
  ShapeMap map = parseXyz(shape.text, std::string(shape.name));
  validateAdmissible(map);
  return map;
}

}  // namespace swarmbuild
