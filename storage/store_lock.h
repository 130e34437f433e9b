#pragma once
// An exclusive, advisory lock on a knowledge base file, so that two daemons never serve one store
// (their in-memory views would diverge). The lock is flock(2) on "<store>.lock", which also
// records the holder's pid; the kernel releases it when the holder exits, however it exits.
#include <memory>
#include <string>

#include "core/status.h"

namespace affordance::storage {

class StoreLock {
 public:
  // Takes the lock without waiting. FailedPrecondition naming the holder's pid when another
  // process holds it; Unavailable when the lock file cannot be created.
  static core::StatusOr<std::unique_ptr<StoreLock>> Acquire(const std::string& store_path);
  ~StoreLock();  // releases the lock
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  StoreLock(int fd, std::string lock_path) : fd_(fd), lock_path_(std::move(lock_path)) {}
  int fd_;
  std::string lock_path_;
};

}  // namespace affordance::storage
