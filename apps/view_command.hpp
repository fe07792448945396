#pragma once

#include "world/view/view_config.hpp"

#include <optional>
#include <string>

namespace swarmbuild {

/// `swarmbuild render RUN`: a picture (and optionally the MRPT scene) of one moment of a run.
struct RenderOptions {
  std::string run;           ///< A run's directory or its events.lcm.
  std::optional<double> at;  ///< Simulated seconds; nullopt: the end of the run.
  std::string out;           ///< The PNG; "": render.png in the run's directory.
  std::string scene;         ///< A .3Dscene file to write too; "": none.
  ViewConfig view;
};

int runRender(const RenderOptions& options);

/// The parameters of a video that are not the pictures' (ViewConfig).
struct AnimateConfig {
  double fps = 24;      ///< Frames per second of video.
  double duration = 8;  ///< Seconds of video; the run's simulated time is spread over them.
  bool orbit = false;   ///< The camera circles the structure once over the video.

  void validate() const { validateFields(*this); }

  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("fps", self.fps, "Frames per second of video", checks::between(1, 120, "1 to 120"));
    v.field("duration", self.duration,
            "Seconds of video, the run's simulated time spread evenly over them",
            FieldCheck{0, 600, true, false, {}, "seconds of video, more than 0 and at most 600"});
    v.field("orbit", self.orbit, "The camera circles the structure once over the video");
  }
};

/// `swarmbuild animate RUN --out FILE.mp4|FILE.gif`: a video of a run, frames evenly spaced in
/// simulated time.
struct AnimateOptions {
  std::string run;
  std::string out;
  bool quiet = false;
  AnimateConfig config;
  ViewConfig view = [] {
    ViewConfig v;
    v.size = "1280x720";
    return v;
  }();
};

int runAnimate(const AnimateOptions& options);

}  // namespace swarmbuild
