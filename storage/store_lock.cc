#include "storage/store_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace affordance::storage {
namespace {

// The pid recorded by the holder, or "unknown".
std::string HolderOf(int fd) {
  char buffer[32] = {0};
  const ssize_t n = pread(fd, buffer, sizeof(buffer) - 1, 0);
  std::string pid = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  const bool digits = !pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos;
  return digits ? pid : "unknown";
}

}  // namespace

core::StatusOr<std::unique_ptr<StoreLock>> StoreLock::Acquire(const std::string& store_path) {
  const std::string lock_path = store_path + ".lock";
  const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) {
    return core::Unavailable("cannot create the lock file " + lock_path + ": " +
                             std::strerror(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = HolderOf(fd);
    close(fd);
    if (error == EWOULDBLOCK) {
      return core::FailedPrecondition("the knowledge base " + store_path +
                                      " is in use by another process (pid " + holder +
                                      "); stop it first or give this daemon another store");
    }
    return core::Unavailable("cannot lock " + lock_path + ": " + std::strerror(error));
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; a second daemon then names the holder "unknown".
  }
  return std::unique_ptr<StoreLock>(new StoreLock(fd, lock_path));
}

StoreLock::~StoreLock() { close(fd_); }

}  // namespace affordance::storage
