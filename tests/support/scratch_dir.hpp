#pragma once
// A fresh, empty directory for one test: TMP/swarmbuild_PREFIX_TEST, removed when the test ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace swarmbuild::support {

class ScratchDir {
 public:
  /// Named after `prefix` and the running test (so that tests running at once never share one).
  explicit ScratchDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() /
              ("swarmbuild_" + prefix + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace swarmbuild::support
