// Writing files so that a crash or an error never leaves a half-written file in
// place of a good one: data goes to a temporary file next to the target, which
// is flushed and renamed over the target only when complete.
//
//   egonav::WriteFileAtomic("session.json", text);      // all at once
//
//   egonav::AtomicFile out("episode_0.hdf5");           // a library writes the file
//   WriteHdf5(out.temp_path(), ...);
//   out.Commit();                                       // rename; dtor removes temp if not committed
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace egonav {

void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

std::string ReadFileBytes(const std::filesystem::path& path, const std::string& what);

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // fsyncs the temporary file and renames it over the target.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Removes the temporary files in `dir` (not below it) that a process which no
// longer runs on this machine left when it was killed mid-write. Returns how
// many it removed. Temporary files of running processes are kept, and so is
// any written to in the last 15 minutes (a writer on another machine).
int RemoveTempFilesOfDeadWriters(const std::filesystem::path& dir);
// Those of one target only (".session.json.tmp.<pid>.<n>" for session.json).
int RemoveTempFilesOfDeadWritersOf(const std::filesystem::path& target);
// The same for entries named ".<name><tag><pid>.<counter>" (regular files, or
// with `directories` folders, removed whole, and only once nothing in them
// changed for 15 minutes): an export's staging folders.
int RemoveLeftoversOfDeadWriters(const std::filesystem::path& dir, const std::string& tag, bool directories);

// One version of a file on disk: a save (a new file renamed over it), an edit
// in place or a copy over it gives another stamp. For "did someone else write
// it since I read it".
struct FileStamp {
  int64_t modified_ns = 0;
  uintmax_t size_bytes = 0;
  uint64_t inode = 0, device = 0;
  friend bool operator==(const FileStamp&, const FileStamp&) = default;
};
std::optional<FileStamp> StampOf(const std::filesystem::path& path);  // nullopt: no such file

// Makes `dir` (and parents); throws Error naming the directory if that fails
// or if it is not writable.
void EnsureWritableDirectory(const std::filesystem::path& dir, const std::string& what);

}  // namespace egonav
