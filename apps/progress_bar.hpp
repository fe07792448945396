#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace swarmbuild {

/// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and pipes
/// stay clean). Redraws at most once per percent.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, bool enabled);
  ~ProgressBar();
  void update(std::size_t done);
  /// Clears the line.
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  int lastPercent_ = -1;
};

}  // namespace swarmbuild
