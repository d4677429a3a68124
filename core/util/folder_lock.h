// An advisory lock on a folder, held by one process at a time: two `egonav
// batch` runs over the same output root (a job array started twice, or a
// rerun while the first still runs) must not both process a video into the
// same folder. It is an open-file-description lock (fcntl F_OFD_SETLK, which
// NFS carries to the server, unlike flock on a folder) on a hidden file
// beside the folder, ".<name>.lock", removed again on release. The lock goes
// with the process, also when it is killed (leaving only that empty file).
//
//   FolderLock lock(item.output_dir);
//   if (lock.state() == FolderLock::kBusy) skip_as_busy();
#pragma once

#include <filesystem>

namespace egonav {

class FolderLock {
 public:
  enum State {
    kHeld,         // this process holds the folder
    kBusy,         // another process (or another FolderLock of this one) holds it
    kUnavailable,  // it cannot be locked (its parent is not writable, a file system without locks): go on unlocked
  };
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  State state() const { return state_; }
  const std::filesystem::path& lock_file() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  State state_ = kUnavailable;
};

}  // namespace egonav
