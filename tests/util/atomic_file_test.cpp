#include "core/util/atomic_file.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

std::string Slurp(const fs::path& p) { return ReadFileBytes(p, "test"); }

TEST(AtomicFile, WritesAndReplacesWholeFile) {
  TempDir dir;
  WriteFileAtomic(dir / "a.txt", "first version");
  EXPECT_EQ(Slurp(dir / "a.txt"), "first version");
  WriteFileAtomic(dir / "a.txt", "v2");
  EXPECT_EQ(Slurp(dir / "a.txt"), "v2");
  // No temporary files left behind.
  int entries = 0;
  for (auto& e : fs::directory_iterator(dir.path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UncommittedWriteLeavesPreviousFileIntact) {
  TempDir dir;
  WriteFileAtomic(dir / "session.json", "saved work");
  {
    AtomicFile out(dir / "session.json");
    std::ofstream(out.temp_path()) << "half-written garbage";
    // Simulated crash: no Commit().
  }
  EXPECT_EQ(Slurp(dir / "session.json"), "saved work");
  int entries = 0;
  for (auto& e : fs::directory_iterator(dir.path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1) << "temporary file must be removed";
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  TempDir dir;
  try {
    WriteFileAtomic(dir / "no" / "such" / "x.txt", "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x.txt"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, UnwritableDirectoryIsAClearError) {
  // /proc is read-only even for root (CI runs as root, where chmod cannot help).
  EXPECT_THROW(WriteFileAtomic("/proc/egonav_x.txt", "x"), Error);
  try {
    EnsureWritableDirectory("/proc/egonav_out", "output");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/egonav_out"), std::string::npos) << e.what();
  }
  if (::geteuid() != 0) {
    TempDir dir;
    fs::create_directory(dir / "ro");
    ::chmod((dir / "ro").c_str(), 0555);
    EXPECT_THROW(WriteFileAtomic(dir / "ro" / "x.txt", "x"), Error);
    EXPECT_THROW(EnsureWritableDirectory(dir / "ro", "output"), Error);
  }
}

TEST(AtomicFile, EnsureWritableDirectoryRejectsAFile) {
  TempDir dir;
  WriteFileAtomic(dir / "file", "x");
  EXPECT_THROW(EnsureWritableDirectory(dir / "file", "output"), Error);
  EnsureWritableDirectory(dir / "new" / "nested", "output");
  EXPECT_TRUE(fs::is_directory(dir / "new" / "nested"));
}

// A run killed mid-write leaves ".<name>.tmp.<pid>.<n>"; the next run into the
// folder removes it, and nothing of a process still running or of the user's.
TEST(AtomicFile, TempFilesOfDeadWritersAreRemoved) {
  TempDir dir;
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ASSERT_GT(gone, 0);
  ::waitpid(gone, nullptr, 0);  // now a pid that runs nothing
  const pid_t running = ::fork();
  if (running == 0) {
    ::pause();
    ::_exit(0);
  }
  ASSERT_GT(running, 0);
  const std::string dead = std::to_string(gone), alive = std::to_string(running);
  const std::vector<std::string> names = {".session.vo_features.bin.tmp." + dead + ".0",
                                          ".session.json.tmp." + dead + ".3", ".session.json.tmp." + alive + ".0",
                                          "notes.tmp." + dead + ".0", ".notes.tmp." + dead + ".bak",
                                          ".x.tmp.+" + dead + ".1", "session.json"};
  // Written an hour ago; one of a dead writer's written just now could be a
  // live writer's on another machine sharing the folder (NFS): it is kept.
  const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const std::string& name : names) {
    WriteFileAtomic(dir / name, "x");
    fs::last_write_time(dir / name, hour_ago);
  }
  const std::string fresh = ".trajectory.tum.tmp." + dead + ".2";
  WriteFileAtomic(dir / fresh, "x");
  EXPECT_EQ(RemoveTempFilesOfDeadWritersOf(dir / "other.json"), 0) << "another target's";
  EXPECT_EQ(RemoveTempFilesOfDeadWritersOf(dir / "session.json"), 1);
  EXPECT_EQ(RemoveTempFilesOfDeadWriters(dir.path()), 1);
  EXPECT_TRUE(fs::exists(dir / fresh)) << "written to in the last quarter of an hour";
  ::kill(running, SIGKILL);
  ::waitpid(running, nullptr, 0);
  EXPECT_FALSE(fs::exists(dir / (".session.vo_features.bin.tmp." + dead + ".0")));
  EXPECT_TRUE(fs::exists(dir / (".session.json.tmp." + alive + ".0"))) << "its writer still runs";
  EXPECT_TRUE(fs::exists(dir / ("notes.tmp." + dead + ".0"))) << "not one of ours";
  EXPECT_TRUE(fs::exists(dir / (".notes.tmp." + dead + ".bak"))) << "not one of ours: no counter";
  EXPECT_TRUE(fs::exists(dir / (".x.tmp.+" + dead + ".1"))) << "not one of ours: a sign";
  EXPECT_TRUE(fs::exists(dir / "session.json"));
}

TEST(ReadFileBytes, NamesTheMissingFile) {
  try {
    ReadFileBytes("/nonexistent/egonav.bin", "weights");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "weights: /nonexistent/egonav.bin: file does not exist");
  }
}

}  // namespace
}  // namespace egonav
