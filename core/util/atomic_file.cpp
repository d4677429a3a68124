#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/util/error.h"

namespace egonav {
namespace fs = std::filesystem;

namespace {
fs::path TempPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::string name(".");
  name += target.filename().string();
  name += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return target.parent_path() / name;
}

void SyncFile(const fs::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)), temp_(TempPathFor(target_)) {
  fs::path parent = target_.parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw Error("output", target_.string(), "directory '" + parent.string() + "' does not exist");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::Commit() {
  if (!fs::exists(temp_))
    throw Error("output", target_.string(), "nothing was written to the temporary file");
  SyncFile(temp_);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw Error("output", target_.string(), "cannot replace file: " + ec.message());
  committed_ = true;
}

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out)
      throw Error("output", path.string(), std::string("cannot write: ") + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw Error("output", path.string(), "write failed (disk full?)");
  }
  file.Commit();
}

namespace {
// The writer's pid in a name ".<target name><tag><pid>.<counter>" (TempPathFor's
// tag ".tmp.", an export's staging folder ".egonav-tmp."; both numbers plain
// digits to the end); 0 for any other name.
pid_t WriterOf(const std::string& name, const std::string& tag) {
  const size_t at = name.rfind(tag);
  if (name.size() < 2 || name[0] != '.' || at == std::string::npos || at == 0) return 0;
  const std::string rest = name.substr(at + tag.size());
  const size_t dot = rest.find('.');
  auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 9 && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (dot == std::string::npos || !digits(rest.substr(0, dot)) || !digits(rest.substr(dot + 1))) return 0;
  return static_cast<pid_t>(std::stol(rest.substr(0, dot)));
}

// Whether `dir` or an entry directly in it changed in the last `minutes`.
bool ChangedRecently(const fs::path& dir, int minutes) {
  const auto since = fs::file_time_type::clock::now() - std::chrono::minutes(minutes);
  std::error_code ec;
  if (fs::last_write_time(dir, ec) > since) return true;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (std::error_code t; fs::last_write_time(it->path(), t) > since) return true;
  return false;
}

// Those whose name starts with `prefix` ("" = all).
int RemoveLeftovers(const fs::path& dir, const std::string& tag, bool directories, const std::string& prefix) {
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(prefix, 0) != 0) continue;
    if (directories ? !it->is_directory(ec) : !it->is_regular_file(ec)) continue;
    const pid_t pid = WriterOf(it->path().filename().string(), tag);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // running (or not ours to ask)
    // A process id means something on this machine only: a folder shared with
    // another (NFS, a container) may hold a live writer's file or staging
    // folder, which is being written to. Leftovers are left a quarter of an hour.
    if (ChangedRecently(it->path(), 15)) continue;
    std::error_code remove_ec;
    if (fs::remove_all(it->path(), remove_ec) > 0 && !remove_ec) ++removed;
  }
  return removed;
}

}  // namespace

std::optional<FileStamp> StampOf(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileStamp{static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec,
                   static_cast<uintmax_t>(st.st_size), static_cast<uint64_t>(st.st_ino),
                   static_cast<uint64_t>(st.st_dev)};
}

int RemoveLeftoversOfDeadWriters(const fs::path& dir, const std::string& tag, bool directories) {
  return RemoveLeftovers(dir, tag, directories, "");
}

int RemoveTempFilesOfDeadWriters(const fs::path& dir) { return RemoveLeftovers(dir, ".tmp.", false, ""); }

int RemoveTempFilesOfDeadWritersOf(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string prefix(".");  // appended apart: GCC 12's -Wrestrict misreads "." + std::string
  prefix += target.filename().string();
  prefix += ".tmp.";
  return RemoveLeftovers(dir, ".tmp.", false, prefix);
}

std::string ReadFileBytes(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(what, path.string(), "file does not exist");
  if (fs::is_directory(path, ec)) throw Error(what, path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(what, path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void EnsureWritableDirectory(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(what, dir.string(), "exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw Error(what, dir.string(), "cannot create directory: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error(what, dir.string(), "directory is not writable");
}

}  // namespace egonav
