#include "storage/backup_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace affordance::storage {
namespace {

core::Status ErrnoStatus(const std::string& context) {
  return core::Unavailable(context + ": " + std::strerror(errno));
}

core::Status FsyncPath(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return ErrnoStatus("open " + path);
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return rc == 0 ? core::Status::Ok() : ErrnoStatus("fsync " + path);
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

core::Status Exists(const std::string& destination) {
  return core::FailedPrecondition("backup destination " + destination + " already exists");
}

}  // namespace

core::Status WriteBackupFile(const std::string& destination,
                             const std::function<core::Status(const std::string& partial)>& write) {
  if (destination.empty()) return core::InvalidArgument("empty backup path");
  struct stat info;
  if (::lstat(destination.c_str(), &info) == 0) return Exists(destination);
  static std::atomic<unsigned> counter{0};
  const std::string partial =
      destination + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  auto remove_partial = [&partial] {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      ::unlink((partial + suffix).c_str());
    }
  };
  core::Status status = write(partial);
  if (status.ok()) status = FsyncPath(partial, O_RDONLY);
  if (status.ok() && ::link(partial.c_str(), destination.c_str()) != 0) {
    status = errno == EEXIST ? Exists(destination) : ErrnoStatus("link " + destination);
  }
  remove_partial();
  if (!status.ok()) return status;
  return FsyncPath(DirectoryOf(destination), O_RDONLY | O_DIRECTORY);
}

}  // namespace affordance::storage
