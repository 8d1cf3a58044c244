#pragma once

// A temporary folder for an integration test's config files and outputs,
// removed with everything in it when the test ends.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace wellclear::integration {

class TempDir {
 public:
  /// /tmp/<prefix>_<pid>_<n>: unique per process and per instance.
  explicit TempDir(const std::string& prefix = "wellclear_test") {
    static int count = 0;
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `text` to a file of the folder and returns its path.
  std::filesystem::path File(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }
  /// The path of `name` in the folder (nothing is written).
  [[nodiscard]] std::string Path(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace wellclear::integration
