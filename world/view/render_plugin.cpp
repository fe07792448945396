// The renderer plugin, libswarmbuild_render.so: the one place MRPT is linked into (see
// world/view/renderer.hpp). Its only exported symbol is the entry point below.
#include "maps/error.hpp"
#include "world/view/attraction_figure.hpp"
#include "world/view/renderer.hpp"
#include "world/view/scene_builder.hpp"
#include "world/view/video_writer.hpp"

#include <fmt/format.h>
#include <mrpt/opengl/COpenGLViewport.h>

namespace swarmbuild {

namespace {

class MrptVideo final : public VideoOutput {
 public:
  MrptVideo(const std::string& path, const ViewConfig& view, double fps)
      : view_(view), writer_(path, view.pixels()[0], view.pixels()[1], fps), renderer_(view) {}

  void add(const RunSnapshot& snap, double turnDegrees) override {
    const mrpt::opengl::COpenGLScene::Ptr scene = buildScene(snap, view_);
    if (turnDegrees != 0) {
      mrpt::opengl::CCamera& camera = scene->getViewport("main")->getCamera();
      camera.setAzimuthDegrees(camera.getAzimuthDegrees() + static_cast<float>(turnDegrees));
    }
    writer_.add(renderer_.render(*scene, snap));
  }
  void finish() override { writer_.finish(); }
  int frames() const override { return writer_.frames(); }

 private:
  ViewConfig view_;
  VideoWriter writer_;
  PictureRenderer renderer_;
};

class MrptRenderer final : public Renderer {
 public:
  std::array<int, 2> writePicture(const RunSnapshot& snap, const ViewConfig& view,
                                  const std::string& png, const std::string& scene) const override {
    const mrpt::opengl::COpenGLScene::Ptr built = buildScene(snap, view);
    const mrpt::img::CImage image = renderPicture(*built, snap, view);
    if (!image.saveToFile(png)) {
      throw Error(fmt::format("--out {}: cannot write the picture", png));
    }
    if (!scene.empty() && !built->saveToFile(scene)) {
      throw Error(fmt::format("--scene {}: cannot write the scene", scene));
    }
    return {static_cast<int>(image.getWidth()), static_cast<int>(image.getHeight())};
  }

  std::unique_ptr<VideoOutput> openVideo(const std::string& path, const ViewConfig& view,
                                         double fps) const override {
    return std::make_unique<MrptVideo>(path, view, fps);
  }

  void writeAttractionFigure(const std::string& path,
                             const std::vector<tank::AttractionResult>& results,
                             double cap) const override {
    swarmbuild::writeAttractionFigure(path, results, cap);
  }
};

}  // namespace

}  // namespace swarmbuild

extern "C" __attribute__((visibility("default"))) const swarmbuild::Renderer* swarmbuild_renderer(
    int interface) {
  static const swarmbuild::MrptRenderer renderer;
  return interface == swarmbuild::kRendererInterface ? &renderer : nullptr;
}
