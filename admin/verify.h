#pragma once
// `affordance-admin verify`: the full integrity check of a knowledge base file.
#include <cstdint>
#include <map>
#include <string>

#include "core/status.h"

namespace affordance::admin {

struct VerifyReport {
  int schema_version = 0;
  std::int64_t instances = 0;
  std::map<std::string, int> labels;  // instances per label
};

// Opens `store_path` (a file or a postgresql:// URI) read-only (a running daemon may hold it)
// and checks, in order: the store (SQLite: PRAGMA integrity_check, every page; both: every
// instance has its labels and blobs), then every instance: its labels and metadata
// against their checksum, every representation blob against its CRC-32 and by decoding it, and
// the learner state. The first finding is the error (DataLoss naming the instance); NotFound
// when there is no file; FailedPrecondition for a schema this binary cannot read.
core::StatusOr<VerifyReport> VerifyStore(const std::string& store_path);

}  // namespace affordance::admin
