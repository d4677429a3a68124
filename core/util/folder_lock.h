// An advisory lock on a folder (flock on the folder itself), held by one
// process at a time: two `egonav batch` runs over the same output root (a job
// array started twice, or a rerun while the first still runs) must not both
// process a video into the same folder. The lock goes with the process, also
// when it is killed, so nothing is left to clean up.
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
    kBusy,         // another process holds it
    kUnavailable,  // it cannot be locked (missing, not readable, a file system without locks): go on unlocked
  };
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  State state() const { return state_; }

 private:
  int fd_ = -1;
  State state_ = kUnavailable;
};

}  // namespace egonav
