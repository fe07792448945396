#include "world/view/video_writer.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace swarmbuild {

namespace {

// A path as one shell word.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string output;
  if (ext == ".mp4") {
    if (width % 2 != 0 || height % 2 != 0) {
      throw Error(
          fmt::format("--size {}x{}: an .mp4 (H.264, yuv420p) needs an even width and "
                      "height",
                      width, height));
    }
    output = "-c:v libx264 -pix_fmt yuv420p -preset veryfast -crf 20 -movflags +faststart";
  } else if (ext == ".gif") {
    output = "-filter_complex \"[0:v]split[a][b];[a]palettegen[p];[b][p]paletteuse\"";
  } else {
    throw Error(fmt::format("--out {}: expected an .mp4 or a .gif file", path));
  }
  const std::string command = fmt::format(
      "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt bgr24 -s {}x{} -r {} -i - {} "
      "{}",
      width, height, fps, output, quoted(path));
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {  // NOLINT(cert-env33-c)
    throw Error(
        fmt::format("{}: ffmpeg not found (Debian's ffmpeg package encodes the video)", path));
  }
  // A stopped ffmpeg makes writes fail (and say so) instead of killing this process.
  std::signal(SIGPIPE, SIG_IGN);
  pipe_ = popen(command.c_str(), "w");  // NOLINT(cert-env33-c): ffmpeg is the encoder asked for
  if (pipe_ == nullptr) throw Error(fmt::format("{}: cannot start ffmpeg", path));
}

VideoWriter::~VideoWriter() {
  if (pipe_ != nullptr) pclose(pipe_);
}

void VideoWriter::add(const mrpt::img::CImage& frame) {
  if (static_cast<int>(frame.getWidth()) != width_ ||
      static_cast<int>(frame.getHeight()) != height_ || frame.channelCount() != 3) {
    throw Error(fmt::format("{}: a frame of {}x{} in a video of {}x{}", path_, frame.getWidth(),
                            frame.getHeight(), width_, height_));
  }
  const auto rowBytes = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    if (std::fwrite(frame.ptrLine<uint8_t>(static_cast<unsigned>(y)), 1, rowBytes, pipe_) !=
        rowBytes) {
      throw Error(fmt::format("{}: ffmpeg stopped taking frames (after {})", path_, frames_));
    }
  }
  ++frames_;
}

void VideoWriter::finish() {
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(fmt::format("{}: ffmpeg failed (exit status {}); is Debian's ffmpeg installed?",
                            path_, WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  }
}

}  // namespace swarmbuild
