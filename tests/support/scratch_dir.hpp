#pragma once
// A fresh, empty directory for one test: TMP/swarmbuild_PREFIX_TEST_XXXXXX, made by mkdtemp (so
// that no other test, process or checkout running at the same time gets the same one) and
// removed with everything in it when the test ends.
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp (POSIX)

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace swarmbuild::support {

class ScratchDir {
 public:
  /// Named after `prefix` and the running test, with a unique suffix; throws
  /// std::filesystem::filesystem_error (the test fails) if it cannot be made.
  explicit ScratchDir(const std::string& prefix) {
    std::string name = "swarmbuild_" + prefix + "_" + testName() + "_XXXXXX";
    // A parameterised test's name holds '/': keep the directory one level deep.
    for (char& ch : name) {
      if (std::isalnum(static_cast<unsigned char>(ch)) == 0 && ch != '_' && ch != '-') ch = '_';
    }
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::vector<char> buffer(path.begin(), path.end());
    buffer.push_back('\0');
    if (mkdtemp(buffer.data()) == nullptr) {
      throw std::filesystem::filesystem_error("mkdtemp", path,
                                              std::error_code(errno, std::generic_category()));
    }
    path_ = buffer.data();
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  static std::string testName() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    return test == nullptr ? "no_test" : test->name();
  }

  std::filesystem::path path_;
};

}  // namespace swarmbuild::support
