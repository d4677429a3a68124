#include "core/util/folder_lock.h"

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace egonav {

namespace {

// A write lock on the whole of `fd`'s file, without waiting: 0, or errno.
int TryLock(int fd) {
  struct flock whole = {};
  whole.l_type = F_WRLCK;
  whole.l_whence = SEEK_SET;
  return ::fcntl(fd, F_OFD_SETLK, &whole) == 0 ? 0 : errno;
}

// ".<name>.lock" beside `folder`, appended piece by piece: GCC 12's -Wrestrict misreads "." + std::string.
std::filesystem::path LockFileOf(const std::filesystem::path& folder) {
  std::string name = ".";
  name += folder.filename().string();
  name += ".lock";
  return folder.parent_path() / name;
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& folder) : path_(LockFileOf(folder)) {
  // A holder removes the file on release: a lock taken on a file another
  // process had just removed guards nothing, so the file locked must still
  // be the one at the path (else try again with the new one).
  for (int attempt = 0; attempt < 5; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) return;  // kUnavailable
    const int error = TryLock(fd_);
    if (error == 0) {
      struct stat held = {}, now = {};
      if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
          held.st_ino == now.st_ino) {
        state_ = kHeld;
        return;
      }
    } else if (error == EAGAIN || error == EACCES) {
      state_ = kBusy;
    }
    ::close(fd_);
    fd_ = -1;
    if (state_ == kBusy || error != 0) return;  // busy, or no locks here (kUnavailable)
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  if (state_ == kHeld) ::unlink(path_.c_str());  // still held: no one else can have locked this file
  ::close(fd_);                                  // releases the lock
}

}  // namespace egonav
