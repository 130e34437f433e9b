#include "engine/calibration_state.h"

#include <spdlog/spdlog.h>

#include <sstream>

#include "storage/calibration_codec.h"

namespace affordance::engine {

std::string CalibrationFingerprint(const core::LearnerConfig& l, const core::OpenSetConfig& o) {
  std::ostringstream out;
  out.precision(9);
  out << core::LearnerKindName(l.learner) << ' ' << core::SimilarityKindName(l.similarity) << ' '
      << core::SimilarityKindName(l.rerank) << ' ' << l.shortlist << ' ' << l.fuse_descriptor << ' '
      << l.k << ' ' << l.distance_weighted << ' ' << l.similarity_config.descriptor_scale << ' '
      << l.similarity_config.icp_error_scale_m << ' ' << o.novelty_neighbours << ' '
      << (o.novel_weight > 0);  // leave-label-out probes run or not
  return out.str();
}

std::string ProvenanceGroup(const storage::InstanceMetadata& metadata) {
  return metadata.source.rfind("mesh:", 0) == 0 ? metadata.source : std::string();
}

void LoadCalibration(storage::KnowledgeStore& store, const core::Learner& learner,
                     core::Calibration* calibration) {
  const std::string fingerprint = CalibrationFingerprint(learner.config(), calibration->config());
  auto blob = store.GetMarker(storage::kCalibrationStateKey);
  if (blob.ok() && !blob->empty()) {
    auto stored = storage::DecodeCalibration(*blob);
    if (stored.ok() && stored->fingerprint == fingerprint) {
      const long before = calibration->probes_run();
      calibration->Restore(learner, std::move(stored->records));
      spdlog::info("open-set calibration restored ({} instances, {} probes redone)",
                   calibration->records().size(), calibration->probes_run() - before);
      if (calibration->probes_run() > before) SaveCalibration(store, learner, *calibration);
      return;
    }
    if (!stored.ok()) spdlog::warn("open-set calibration: {}", stored.status().ToString());
  } else if (!blob.ok()) {
    spdlog::warn("open-set calibration: {}", blob.status().ToString());
  }
  calibration->Refit(learner);
  spdlog::info("open-set calibration fitted on {} instances", calibration->records().size());
  SaveCalibration(store, learner, *calibration);
}

void SaveCalibration(storage::KnowledgeStore& store, const core::Learner& learner,
                     const core::Calibration& calibration) {
  storage::StoredCalibration stored;
  stored.fingerprint = CalibrationFingerprint(learner.config(), calibration.config());
  for (const auto& [id, record] : calibration.records()) stored.records.push_back(record);
  const core::Status status =
      store.SetMarker(storage::kCalibrationStateKey, storage::EncodeCalibration(stored));
  if (!status.ok()) spdlog::warn("open-set calibration not saved: {}", status.ToString());
}

}  // namespace affordance::engine
