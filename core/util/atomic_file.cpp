#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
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

int RemoveTempFilesOfDeadWriters(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    // TempPathFor's names: ".<target name>.tmp.<pid>.<counter>".
    const std::string name = entry.path().filename().string();
    const size_t tag = name.rfind(".tmp.");
    if (name.empty() || name[0] != '.' || tag == std::string::npos || tag == 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + tag + 5, &end, 10);
    if (pid <= 0 || *end != '.' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // running (or not ours to ask)
    if (fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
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
