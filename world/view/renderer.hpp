#pragma once

// The pictures of runs, behind one interface free of MRPT. MRPT, and with it OpenCV, GDAL and
// some 150 more shared libraries, is linked only into the renderer plugin,
// libswarmbuild_render.so, built beside the program and loaded the first time a command draws
// (render, animate, tank's figure). The commands that draw nothing never load those libraries:
// loading them took 0.13 s of every start, a fifth of a short fluidic run.

#include "world/tank/attraction_result.hpp"
#include "world/view/run_snapshot.hpp"
#include "world/view/view_config.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace swarmbuild {

/// A video being written, one frame per moment of a run.
class VideoOutput {
 public:
  virtual ~VideoOutput() = default;
  /// Draws `snap` and appends it as the next frame, the camera turned `turnDegrees` in azimuth
  /// from the view's. Throws Error if the encoder stopped.
  virtual void add(const RunSnapshot& snap, double turnDegrees) = 0;
  /// Waits for the encoder to write the file. Throws Error naming the path if it failed.
  virtual void finish() = 0;
  virtual int frames() const = 0;
};

/// What draws. One instance lives in the plugin for the rest of the process.
class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Draws `snap` with `view`, writes the picture as a PNG to `png` and, unless `scene` is
  /// empty, its MRPT scene (.3Dscene) there. Returns the picture's width and height. Throws
  /// Error naming the file that cannot be written.
  virtual std::array<int, 2> writePicture(const RunSnapshot& snap, const ViewConfig& view,
                                          const std::string& png,
                                          const std::string& scene) const = 0;
  /// Starts a video of pictures of `view`'s size at `fps` frames per second, written to `path`
  /// (.mp4 or .gif) by Debian's ffmpeg. Throws Error naming the path for another extension, an
  /// odd size for an .mp4, or an ffmpeg that cannot be started.
  virtual std::unique_ptr<VideoOutput> openVideo(const std::string& path, const ViewConfig& view,
                                                 double fps) const = 0;
  /// Writes the paper's Fig. 8(c) (a histogram of attraction times per configuration, 1 s bins,
  /// with the fitted exponential's expected counts) and Fig. 8(d) (the means with their
  /// standard errors) side by side as a PNG. Throws Error naming the path if it cannot be
  /// written.
  virtual void writeAttractionFigure(const std::string& path,
                                     const std::vector<tank::AttractionResult>& results,
                                     double cap) const = 0;
};

/// The plugin's renderer, loaded on the first call and kept loaded: the plugin named by the
/// environment variable SWARMBUILD_RENDER_PLUGIN if it is set, else libswarmbuild_render.so in
/// the directory of the running program. Throws Error naming the plugin's path and the loader's
/// reason when it cannot be loaded or is of another build.
const Renderer& renderer();

/// The plugin's one exported function (C linkage): returns its renderer if `interface` is the
/// version of this header it was built with (kRendererInterface), else nullptr.
using RendererEntry = const Renderer* (*)(int interface);
inline constexpr const char* kRendererEntry = "swarmbuild_renderer";
inline constexpr int kRendererInterface = 1;

}  // namespace swarmbuild
