// SPDX-License-Identifier: MIT
#include "dem/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>

#include "dem/error.hpp"

namespace dem {
namespace {

std::string holder_pid(int fd) {
  char buf[32] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

}  // namespace

std::filesystem::path FileLock::lock_path(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".lock");
}

FileLock::FileLock(const std::filesystem::path& target, std::string_view what, Mode mode, bool quiet)
    : path_(lock_path(target)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw ResourceError(path_.string() + ": cannot create the lock file of the " + std::string(what) + ": " +
                        std::strerror(errno));
  int rc = 0;
  while ((rc = ::flock(fd_, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }
  if (rc != 0) {
    const int err = errno;
    if (err != EWOULDBLOCK) {
      ::close(fd_);
      throw ResourceError(path_.string() + ": cannot lock the " + std::string(what) + ": " + std::strerror(err));
    }
    was_free_ = false;
    const std::string who = holder_pid(fd_);
    if (mode == Mode::Fail) {
      ::close(fd_);
      throw InputError(target.string() + ": the " + std::string(what) + " is in use by another demcal process (pid " +
                       who + "); wait for it to finish or use another file");
    }
    if (!quiet)
      std::cerr << "waiting: the " << what << " " << target.string() << " is in use by another demcal process (pid "
                << who << ")" << std::endl;
    while ((rc = ::flock(fd_, LOCK_EX)) != 0 && errno == EINTR) {
    }
    if (rc != 0) {
      const int e2 = errno;
      ::close(fd_);
      throw ResourceError(path_.string() + ": cannot lock the " + std::string(what) + ": " + std::strerror(e2));
    }
  }
  // Our pid, for the message of the next process that finds the lock taken.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

}  // namespace dem
