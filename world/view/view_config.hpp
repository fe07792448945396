#pragma once

// How a moment of a run is drawn: the flags of `render` and `animate`. Free of MRPT, so that
// the program can parse and check them without loading the renderer (world/view/renderer.hpp).

#include "planner/config_fields.hpp"

#include <array>
#include <string>
#include <string_view>

namespace swarmbuild {

/// The camera presets of `render`.
enum class ViewPreset { kIso, kTop, kFront, kSide };
ViewPreset parseViewPreset(std::string_view name);  ///< Throws Error naming the flag.
std::string_view toString(ViewPreset view);

/// How a moment of a run is drawn. One field list (planner/config_fields.hpp) gives the flags.
struct ViewConfig {
  std::string size = "1920x1080";  ///< WIDTHxHEIGHT in pixels.
  ViewPreset view = ViewPreset::kIso;
  std::string camera;  ///< "AZIMUTH,ELEVATION,DISTANCE" (degrees, degrees, cells); "": the view's.
  bool ghost = true;   ///< Draw the target's missing cells as translucent ghosts.

  /// Throws Error naming the flag for a bad size or camera.
  void validate() const;
  /// The image size, pixels.
  std::array<int, 2> pixels() const;

  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.text("size", self.size, "Image size in pixels, WIDTHxHEIGHT (16 to 8192 each)");
    v.choice("view", self.view, "Camera preset: iso, top, front or side",
             FieldChoice<ViewPreset>{parseViewPreset,
                                     [](const ViewPreset& p) { return std::string(toString(p)); }});
    v.text("camera", self.camera,
           "Camera AZIMUTH,ELEVATION,DISTANCE (degrees, degrees, cells from the structure's "
           "centre); overrides --view");
    v.choice("ghost", self.ghost, "Draw the target's missing cells as translucent ghosts: on|off",
             FieldChoice<bool>{[](std::string_view s) { return parseOnOff("ghost", s); },
                               [](const bool& on) { return std::string(on ? "on" : "off"); }});
  }

 private:
  static bool parseOnOff(std::string_view flag, std::string_view value);
};

}  // namespace swarmbuild
