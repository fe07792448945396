#pragma once

#include <mrpt/img/CImage.h>

#include <cstdio>
#include <string>

namespace swarmbuild {

/// Encodes pictures of one size into a video with Debian's `ffmpeg`, run as a process that
/// reads raw frames on its standard input: H.264 in an .mp4 (yuv420p, playable anywhere) or an
/// animated .gif (with a palette made from the frames).
class VideoWriter {
 public:
  /// Starts ffmpeg writing `path` (.mp4 or .gif) at `fps` frames per second of `width` x
  /// `height` pixels. Throws Error naming the path for another extension, an odd size for an
  /// .mp4, or an ffmpeg that cannot be started.
  VideoWriter(const std::string& path, int width, int height, double fps);
  /// Stops ffmpeg if finish() was not called (the file is then incomplete).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame; it must have the writer's size. Throws Error if ffmpeg stopped.
  void add(const mrpt::img::CImage& frame);
  /// Waits for ffmpeg to write the file. Throws Error naming the path if it failed.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_;
  std::FILE* pipe_ = nullptr;
  int frames_ = 0;
};

}  // namespace swarmbuild
