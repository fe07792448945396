#include "apps/view_command.hpp"

#include "apps/progress_bar.hpp"
#include "maps/error.hpp"
#include "world/view/renderer.hpp"
#include "world/view/run_snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

namespace swarmbuild {

namespace {

namespace fs = std::filesystem;

// Where a picture of `run` goes when --out is not given: beside its log.
fs::path defaultPicture(const std::string& run) {
  const fs::path path(run);
  return (fs::is_directory(path) ? path : path.parent_path()) / "render.png";
}

void requireExtension(const std::string& flag, const fs::path& path, const std::string& ext) {
  if (path.extension() != ext) {
    throw Error(fmt::format("{} {}: expected a {} file", flag, path.string(), ext));
  }
}

}  // namespace

int runRender(const RenderOptions& options) {
  options.view.validate();
  const fs::path out = options.out.empty() ? defaultPicture(options.run) : fs::path(options.out);
  requireExtension("--out", out, ".png");
  if (!options.scene.empty()) requireExtension("--scene", options.scene, ".3Dscene");

  const RunSnapshot snapshot = snapshotAt(options.run, options.at);
  const Renderer& draw = renderer();
  const auto start = std::chrono::steady_clock::now();  // a figure only
  const std::array<int, 2> size =
      draw.writePicture(snapshot, options.view, out.string(), options.scene);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("swarmbuild render: {} at {:.1f} s of {:.1f} s: {} of {} cubes, {} sites, {} robots\n",
             snapshot.log, toSeconds(snapshot.at), toSeconds(snapshot.end), snapshot.built.size(),
             snapshot.targetCubes(), snapshot.sites.size(), snapshot.robots.size());
  fmt::print("wrote {} ({}x{}, {:.2f} s to build and render){}\n", out.string(), size[0], size[1],
             seconds, options.scene.empty() ? "" : fmt::format(" and {}", options.scene));
  return 0;
}

int runAnimate(const AnimateOptions& options) {
  options.config.validate();
  options.view.validate();
  if (options.out.empty()) throw Error("--out: the video to write is required (.mp4 or .gif)");
  const std::array<int, 2> size = options.view.pixels();
  const RunLog log(options.run);
  const int frames =
      std::max(2, static_cast<int>(std::lround(options.config.fps * options.config.duration)));
  std::vector<SimTime> times;
  for (int i = 0; i < frames; ++i) times.push_back(log.end() * i / (frames - 1));

  const std::unique_ptr<VideoOutput> video =
      renderer().openVideo(options.out, options.view, options.config.fps);
  const auto start = std::chrono::steady_clock::now();  // a figure only
  const std::vector<RunSnapshot> moments = log.at(times);
  ProgressBar bar("animating " + moments.front().shape, moments.size(), !options.quiet);
  for (std::size_t i = 0; i < moments.size(); ++i) {
    const double turn = options.config.orbit ? 360.0 * static_cast<double>(i) / frames : 0.0;
    video->add(moments[i], turn);
    bar.update(i + 1);
  }
  bar.finish();
  video->finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("swarmbuild animate: {}: {} frames of {}x{} at {:g} fps, 0 to {:.1f} s simulated\n",
             log.path(), video->frames(), size[0], size[1], options.config.fps,
             toSeconds(log.end()));
  fmt::print("wrote {} ({:.1f} s of video, {:.2f} s to make, {:.3f} s per frame)\n", options.out,
             video->frames() / options.config.fps, seconds, seconds / video->frames());
  return 0;
}

}  // namespace swarmbuild
