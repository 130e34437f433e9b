#pragma once
// `affordance-admin migrate`: copies a knowledge base from one store to another (SQLite file or
// PostgreSQL URI, either way) and proves the copy.
#include <cstdint>
#include <string>

#include "core/status.h"

namespace affordance::admin {

struct MigrateReport {
  std::int64_t instances = 0;  // copied and verified
  std::size_t markers = 0;
  std::string from, to;            // the stores' locators as shown (no password)
  std::int64_t taught_clouds = 0;  // instances whose taught cloud was copied (and read back)
};

// Opens `from` read-only (it must exist) and `to` (created when missing; FailedPrecondition when
// it already holds instances or a learner state), copies every instance with its id, metadata,
// labels, IB3 record and representation, the learner state and the markers in one transaction,
// then the taught clouds (KnowledgeStore::PutTaughtCloud) one by one, then reads the copy back and
// compares counts, ids, per-instance checksums (storage::InstanceChecksum), markers and the learner
// state; DataLoss names the first difference.
core::StatusOr<MigrateReport> MigrateStore(const std::string& from, const std::string& to);

}  // namespace affordance::admin
