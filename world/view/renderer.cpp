#include "world/view/renderer.hpp"

#include "maps/error.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace swarmbuild {

namespace {

namespace fs = std::filesystem;

std::string pluginPath() {
  if (const char* path = std::getenv("SWARMBUILD_RENDER_PLUGIN"); path != nullptr && *path) {
    return path;
  }
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (error) {
    throw Error(
        fmt::format("the renderer plugin: cannot find the running program ({}); set "
                    "SWARMBUILD_RENDER_PLUGIN to libswarmbuild_render.so's path",
                    error.message()));
  }
  return (program.parent_path() / "libswarmbuild_render.so").string();
}

const Renderer* load() {
  const std::string path = pluginPath();
  // Never closed: the renderer and the videos it makes live in the plugin.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  const auto fail = [&](const std::string& why) {
    return Error(
        fmt::format("the renderer plugin {}: {} (it is built with the swarmbuild "
                    "target; SWARMBUILD_RENDER_PLUGIN names another)",
                    path, why));
  };
  if (handle == nullptr) throw fail(dlerror());
  const auto entry = reinterpret_cast<RendererEntry>(dlsym(handle, kRendererEntry));
  const Renderer* r = entry != nullptr ? entry(kRendererInterface) : nullptr;
  if (r == nullptr) {
    dlclose(handle);  // not our plugin, or not of this build: let it go
    throw fail(entry == nullptr ? fmt::format("no {} in it", kRendererEntry)
                                : std::string("it was built from another version of swarmbuild"));
  }
  return r;
}

}  // namespace

const Renderer& renderer() {
  static std::once_flag once;
  static const Renderer* loaded = nullptr;
  std::call_once(once, [] { loaded = load(); });
  return *loaded;
}

}  // namespace swarmbuild
