#pragma once
// Keeping the open-set calibration (core/learning/calibration.h) of the daemon's knowledge base
// durable: restored at start-up when it was probed with the same learner configuration (else
// refitted), saved after every change. The calibration can always be rebuilt from the
// instances, so a failed save is logged, not fatal.
#include <string>

#include "core/learning/calibration.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {

// What the calibration records depend on besides the instances.
std::string CalibrationFingerprint(const core::LearnerConfig& learner,
                                   const core::OpenSetConfig& open_set);

// The calibration group of a stored instance (core::Calibration::SetGroup): every rendered view
// of one mesh ("mesh:<name> fnv1a64:<hash>", client/mesh_entries.h) is one; "" otherwise.
std::string ProvenanceGroup(const storage::InstanceMetadata& metadata);

// Restores from the store, or refits (and saves) when nothing matching is stored.
void LoadCalibration(storage::KnowledgeStore& store, const core::Learner& learner,
                     core::Calibration* calibration);
void SaveCalibration(storage::KnowledgeStore& store, const core::Learner& learner,
                     const core::Calibration& calibration);

}  // namespace affordance::engine
