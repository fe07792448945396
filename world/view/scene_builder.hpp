#pragma once

#include "world/view/run_snapshot.hpp"
#include "world/view/view_config.hpp"

#include <mrpt/img/CImage.h>
#include <mrpt/opengl/COpenGLScene.h>

namespace mrpt::opengl {
class CFBORender;
}

#include <array>
#include <memory>
#include <string>

namespace swarmbuild {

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
