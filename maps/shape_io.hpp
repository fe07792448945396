#pragma once

#include "maps/shape_map.hpp"

#include <iosfwd>
#include <string>
#include <string_view>

namespace swarmbuild {

/// The shape-map file formats; the file extension picks one (see shapeFormatForPath).
enum class ShapeFormat {
  kXyz,     ///< .xyz .txt .csv: one cube per line, "x y z" (blanks or commas), '#' comments.
  kLayers,  ///< .layers: ASCII layers for hand-editing (docs/shape-maps.md).
  kVox,     ///< .vox: MagicaVoxel (single model).
  kBinvox,  ///< .binvox: binvox run-length voxel grid.
};

/// The format for a path's extension (case-insensitive). Throws Error naming the path and the
/// supported extensions when the extension is unknown.
ShapeFormat shapeFormatForPath(const std::string& path);

/// Parsers. `source` names the input in error texts ("file:line: what was expected").
/// They check syntax and duplicates, not admissibility. The voxel formats are shifted so that
/// their lowest voxel lies at z = 0 (on the ground); x and y are kept.
ShapeMap parseXyz(std::string_view text, const std::string& source);
ShapeMap parseLayers(std::string_view text, const std::string& source);
ShapeMap parseVox(std::string_view bytes, const std::string& source);
ShapeMap parseBinvox(std::string_view bytes, const std::string& source);

/// Writers, for conversion and tests: each writes what its parser reads back unchanged
/// (for the voxel formats: after shifting the map to the origin).
void writeXyz(const ShapeMap& map, std::ostream& out);
void writeLayers(const ShapeMap& map, std::ostream& out);
void writeVox(const ShapeMap& map, std::ostream& out);
void writeBinvox(const ShapeMap& map, std::ostream& out);

/// Reads a file in the format its extension names and checks it is admissible
/// (validateAdmissible). Throws Error for a missing or unreadable file, a bad file or an
/// inadmissible shape.
ShapeMap readShapeFile(const std::string& path);

/// Resolves a MAP argument: an existing file, else the name of a built-in shape. Throws Error
/// naming the argument and listing the built-in names when it is neither.
ShapeMap loadShape(const std::string& mapOrName);

}  // namespace swarmbuild
