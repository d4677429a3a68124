// Helpers shared by the test binaries.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace egonav::testing {

// The message of the egonav::Error that `fn` throws ("" when it throws none).
template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The project root (set by CMake).
inline std::filesystem::path SourceDir() { return EGONAV_SOURCE_DIR; }

// ../shared/data, or $EGONAV_TEST_DATA; nullopt on a user's machine.
inline std::optional<std::filesystem::path> SharedDataDir() {
  if (const char* env = std::getenv("EGONAV_TEST_DATA")) return std::filesystem::path(env);
  std::filesystem::path dir = SourceDir() / ".." / "shared" / "data";
  if (std::filesystem::is_directory(dir)) return std::filesystem::canonical(dir);
  return std::nullopt;
}

// A fresh, empty temporary directory removed at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "egonav_test_XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace egonav::testing

// Skips the current test with a clear message when ../shared/data/<sub> is absent.
#define EGONAV_REQUIRE_SHARED_DATA(var, sub)                                              \
  auto var##_root = ::egonav::testing::SharedDataDir();                                   \
  if (!var##_root || !std::filesystem::exists(*var##_root / (sub)))                       \
    GTEST_SKIP() << "shared test data '" << (sub) << "' not found (set EGONAV_TEST_DATA " \
                    "or place ../shared/data beside the project); skipping";             \
  const std::filesystem::path var = *var##_root / (sub)
