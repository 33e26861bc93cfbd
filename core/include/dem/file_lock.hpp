// SPDX-License-Identifier: MIT
#pragma once
/// Advisory whole-file lock (flock(2), exclusive) on a hidden sibling ".<name>.lock" of a file that
/// several demcal processes may update: the calibration history, a cached packing. A second process
/// on the same file waits (saying so on stderr, with the holder's pid) or, with Mode::Fail, is
/// refused with an InputError. The lock goes with the process (kill -9 included): there is nothing
/// stale to clean. Advisory: only demcal honours it.
#include <filesystem>
#include <string>
#include <string_view>

namespace dem {

class FileLock {
 public:
  enum class Mode { Wait, Fail };
  /// Locks `target` (the file being protected; the lock file sits next to it). `what` names it in
  /// messages ("calibration history"). ResourceError when the lock file cannot be created.
  FileLock(const std::filesystem::path& target, std::string_view what, Mode mode = Mode::Wait, bool quiet = false);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

  /// True when the lock could be taken without waiting (nobody else held it).
  [[nodiscard]] bool was_free() const { return was_free_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// The lock file of `target`.
  [[nodiscard]] static std::filesystem::path lock_path(const std::filesystem::path& target);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool was_free_ = true;
};

}  // namespace dem
