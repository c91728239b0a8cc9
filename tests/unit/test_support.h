#pragma once
// Helpers shared by the unit tests: where the fixtures are, temporary files that clean up, and
// checks that a call is refused with a given message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionlab::test_support {

// f() must throw std::invalid_argument whose message contains `fragment`.
template <typename F>
void expectInvalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// The message of the `Error` that f() throws; "no error" when it throws none.
template <typename Error, typename F>
std::string errorMessageOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

inline std::string testData(const std::string& relative) {
  return std::string(MOTIONLAB_TEST_DATA_DIR) + "/" + relative;
}
inline std::string cmuData(const std::string& name) {
  return std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35/" + name;
}

// A unique file name in the temporary folder, removed when the object goes out of scope.
class TempPath {
 public:
  explicit TempPath(const std::string& name) {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("motionlab_" + std::to_string(device()) + "_" + name);
  }
  ~TempPath() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// A fresh folder in the temporary folder, removed with everything in it when the object goes
// out of scope.
class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("motionlab_dir_" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Writes `content` (bytes as they are) to the named file and returns its path.
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }
  // The names of the files in the folder, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> result;
    for (const auto& entry : std::filesystem::directory_iterator(path_))
      result.push_back(entry.path().filename().string());
    std::sort(result.begin(), result.end());
    return result;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace motionlab::test_support
