#pragma once

#include "planner/config_fields.hpp"
#include "world/view/run_snapshot.hpp"

#include <mrpt/img/CImage.h>
#include <mrpt/opengl/COpenGLScene.h>

namespace mrpt::opengl {
class CFBORender;
}

#include <array>
#include <memory>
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

/// The MRPT scene of one moment: the built cubes coloured by placement time (one merged mesh of
/// their visible faces, so that structures of 100,000 cubes draw whole); the
/// target's missing cells as translucent ghosts; the promoted sites highlighted; robots as
/// bodies coloured by mode, with the cube they carry; the ground and its grid; the camera of
/// the view on the "main" viewport. Lattice cell (x, y, z) is the unit
/// cube [x, x+1] x [y, y+1] x [z, z+1]; the ground is z = 0.
mrpt::opengl::COpenGLScene::Ptr buildScene(const RunSnapshot& snapshot, const ViewConfig& view);

/// Renders pictures offscreen at `view`'s size (MRPT's CFBORender over EGL: no display is
/// needed), with the caption and the colour bar of placement times drawn over them. One EGL
/// context for all the pictures it renders (the frames of a video).
class PictureRenderer {
 public:
  explicit PictureRenderer(const ViewConfig& view);
  ~PictureRenderer();
  PictureRenderer(const PictureRenderer&) = delete;
  PictureRenderer& operator=(const PictureRenderer&) = delete;

  /// The picture of `snap` from `scene` (buildScene's), from its "main" viewport's camera.
  mrpt::img::CImage render(const mrpt::opengl::COpenGLScene& scene, const RunSnapshot& snap);

 private:
  std::array<int, 2> size_;
  std::unique_ptr<mrpt::opengl::CFBORender> fbo_;
};

/// PictureRenderer(view).render(scene, snap): one picture.
mrpt::img::CImage renderPicture(const mrpt::opengl::COpenGLScene& scene, const RunSnapshot& snap,
                                const ViewConfig& view);
/// The caption of a picture of `snap`: shape, command, t, cubes built of total, robots active.
std::string caption(const RunSnapshot& snap);

/// The colour of a cube placed at `t` in a run that ends at `end` (MRPT's jet colour map).
mrpt::img::TColor placementColour(SimTime t, SimTime end);
/// The colour a robot in `mode` is drawn with.
mrpt::img::TColor robotColour(RobotMode mode);

}  // namespace swarmbuild
