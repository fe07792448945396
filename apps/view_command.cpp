#include "apps/view_command.hpp"

#include "maps/error.hpp"
#include "world/view/run_snapshot.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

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
  const auto start = std::chrono::steady_clock::now();  // a figure only
  const mrpt::opengl::COpenGLScene::Ptr scene = buildScene(snapshot, options.view);
  const mrpt::img::CImage image = renderPicture(*scene, snapshot, options.view);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!image.saveToFile(out.string())) {
    throw Error(fmt::format("--out {}: cannot write the picture", out.string()));
  }
  if (!options.scene.empty() && !scene->saveToFile(options.scene)) {
    throw Error(fmt::format("--scene {}: cannot write the scene", options.scene));
  }
  fmt::print("swarmbuild render: {} at {:.1f} s of {:.1f} s: {} of {} cubes, {} sites, {} robots\n",
             snapshot.log, toSeconds(snapshot.at), toSeconds(snapshot.end), snapshot.built.size(),
             snapshot.targetCubes(), snapshot.sites.size(), snapshot.robots.size());
  fmt::print("wrote {} ({}x{}, {:.2f} s to build and render){}\n", out.string(), image.getWidth(),
             image.getHeight(), seconds,
             options.scene.empty() ? "" : fmt::format(" and {}", options.scene));
  return 0;
}

}  // namespace swarmbuild
