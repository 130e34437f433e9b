#pragma once
// The open-set calibration records (core/learning/calibration.h) as a versioned text blob for
// KnowledgeStore::SaveState, with the fingerprint of the learner configuration they were
// probed with (records of another configuration are refitted, not restored).
#include <string>
#include <string_view>
#include <vector>

#include "core/learning/calibration.h"
#include "core/status.h"

namespace affordance::storage {

inline constexpr const char kCalibrationStateKey[] = "calibration";

struct StoredCalibration {
  std::string fingerprint;
  std::vector<core::CalibrationRecord> records;
};

std::string EncodeCalibration(const StoredCalibration& calibration);
// DataLoss for a malformed blob or an unknown format version.
core::StatusOr<StoredCalibration> DecodeCalibration(std::string_view bytes);

}  // namespace affordance::storage
