#pragma once
// Writing a backup file so that its destination is never a partial file: the copy is written
// under a private temporary name beside the destination, made durable, then linked into place
// (link() refuses to replace a file created meanwhile) and the directory synced.
#include <functional>
#include <string>

#include "core/status.h"

namespace affordance::storage {

// InvalidArgument for an empty destination, FailedPrecondition when it exists (also when it
// appears while `write` runs); otherwise calls write(partial) to produce the copy at `partial`
// and publishes it. The partial file (and any -wal/-shm beside it) is removed whatever happens.
core::Status WriteBackupFile(const std::string& destination,
                             const std::function<core::Status(const std::string& partial)>& write);

}  // namespace affordance::storage
