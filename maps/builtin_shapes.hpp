#pragma once

#include "maps/shape_map.hpp"

#include <span>
#include <string_view>

namespace swarmbuild {

/// A shape shipped with swarmbuild: the text of its file under maps/ (.xyz format), compiled
/// into the program so that it runs from anywhere.
struct BuiltinShape {
  std::string_view name;         ///< e.g. "hand"; also the file maps/<name>.xyz.
  std::string_view description;  ///< The file's "# description:" comment.
  std::string_view text;         ///< The whole file.
};

/// Every built-in shape, sorted by name.
std::span<const BuiltinShape> builtinShapes();

/// The built-in shape of that name, or nullptr.
const BuiltinShape* findBuiltinShape(std::string_view name);

/// Parses and validates a built-in shape (source = its name).
ShapeMap loadBuiltinShape(const BuiltinShape& shape);

}  // namespace swarmbuild
