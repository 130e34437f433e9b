#include "core/learning/calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace affordance::core {
namespace {

bool SharesLabel(const Instance& a, const Instance& b) {
  for (const std::string& l : a.labels)
    if (std::binary_search(b.labels.begin(), b.labels.end(), l)) return true;
  return false;
}

std::string JoinLabels(const std::vector<std::string>& labels) {
  std::string out;
  for (const std::string& l : labels) out += (out.empty() ? "" : ";") + l;
  return out;
}

bool DependsOnAny(const ProbeRecord& record, const std::set<InstanceId>& ids) {
  for (InstanceId id : record.depends)
    if (ids.count(id)) return true;
  return false;
}

}  // namespace

double NoveltySimilarity(const Classification& c, int neighbours) {
  const std::size_t n = std::min<std::size_t>(c.nearest.size(), std::max(1, neighbours));
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += c.nearest[i].similarity;
  return n ? sum / n : 0.0;
}

namespace {

ProbeRecord RunProbe(const Learner& learner, const Instance& instance, bool novel, int neighbours) {
  const ExcludeFn excluded = [&instance, novel](const Instance& other) {
    return novel ? SharesLabel(instance, other) : other.id == instance.id;
  };
  ProbeRecord record;
  StatusOr<Probe> probe = learner.ProbeExcluding(instance.representation, excluded);
  if (!probe.ok()) return record;
  const Classification& c = probe->classification;
  record.valid = !c.nearest.empty() && !c.labels.empty();
  if (!record.valid) return record;
  record.nearest = NoveltySimilarity(c, neighbours);
  record.top_score = c.labels.front().score;
  record.correct = PredictedLabels(c) == instance.labels;
  record.admit_similarity = probe->admit_similarity;
  record.depends = std::move(probe->depends);
  return record;
}

}  // namespace

void Calibration::set_config(const OpenSetConfig& config) {
  config_ = config;
  Fit();
}

void Calibration::Probe(const Learner& learner,
                        const std::vector<std::pair<InstanceId, bool>>& which) {
  std::map<InstanceId, const Instance*> by_id;
  for (const auto& instance : learner.instances()) by_id[instance->id] = instance.get();
  for (const auto& [id, novel] : which) {
    const auto it = by_id.find(id);
    if (it == by_id.end()) continue;
    CalibrationRecord& record = records_[id];
    record.id = id;
    (novel ? record.novel : record.held_out) =
        RunProbe(learner, *it->second, novel, config_.novelty_neighbours);
    ++probes_run_;
  }
}

void Calibration::Refit(const Learner& learner) {
  records_.clear();
  std::vector<std::pair<InstanceId, bool>> all;
  for (const auto& instance : learner.instances()) {
    all.emplace_back(instance->id, false);
    all.emplace_back(instance->id, true);
  }
  Probe(learner, all);
  Fit();
}

void Calibration::Update(const Learner& learner, const std::vector<InstanceId>& added,
                         const std::vector<InstanceId>& removed) {
  const std::set<InstanceId> gone(removed.begin(), removed.end());
  const std::set<InstanceId> fresh(added.begin(), added.end());
  for (InstanceId id : gone) records_.erase(id);
  std::map<InstanceId, const Instance*> by_id;
  for (const auto& instance : learner.instances()) by_id[instance->id] = instance.get();
  std::vector<std::pair<InstanceId, bool>> redo;
  for (const auto& [id, record] : records_) {
    const auto it = by_id.find(id);
    if (it == by_id.end() || fresh.count(id)) continue;
    bool held_out = !record.held_out.valid || DependsOnAny(record.held_out, gone);
    bool novel = DependsOnAny(record.novel, gone);
    for (InstanceId new_id : fresh) {
      const auto n = by_id.find(new_id);
      if (n == by_id.end() || (held_out && novel)) continue;
      // Only a new instance that can enter this probe's shortlist (or vote) can change it.
      const double s = learner.FirstStageSimilarity(it->second->representation, *n->second);
      held_out = held_out || s >= record.held_out.admit_similarity;
      if (!SharesLabel(*it->second, *n->second))
        novel = novel || !record.novel.valid || s >= record.novel.admit_similarity;
    }
    if (held_out) redo.emplace_back(id, false);
    if (novel) redo.emplace_back(id, true);
  }
  for (InstanceId id : fresh) {
    redo.emplace_back(id, false);
    redo.emplace_back(id, true);
  }
  Probe(learner, redo);
  Fit();
}

void Calibration::Restore(const Learner& learner, std::vector<CalibrationRecord> records) {
  records_.clear();
  std::set<InstanceId> held;
  for (const auto& instance : learner.instances()) held.insert(instance->id);
  for (CalibrationRecord& r : records)
    if (held.count(r.id)) records_[r.id] = std::move(r);
  std::vector<std::pair<InstanceId, bool>> missing;
  for (InstanceId id : held)
    if (!records_.count(id)) {
      missing.emplace_back(id, false);
      missing.emplace_back(id, true);
    }
  Probe(learner, missing);
  Fit();
}

Eigen::Vector2d Calibration::Features(double nearest, double top_score) const {
  return {std::log(std::max(nearest, 1e-12) / reference_), top_score};
}

void Calibration::Fit() {
  std::vector<double> nearest;
  int novel_count = 0;
  for (const auto& [id, r] : records_) {
    if (r.held_out.valid) nearest.push_back(r.held_out.nearest);
    novel_count += r.novel.valid;
  }
  fitted_ = nearest.size() >= 2;
  if (!fitted_) return;
  std::sort(nearest.begin(), nearest.end());
  reference_ = std::max(nearest[nearest.size() / 2], 1e-12);
  const auto at = static_cast<std::size_t>(config_.novelty_quantile * (nearest.size() - 1));
  novelty_threshold_ = config_.novelty_factor * nearest[at];
  std::vector<PlattExample> examples;
  const double novel_weight =
      novel_count ? config_.novel_weight * double(nearest.size()) / novel_count : 0.0;
  for (const auto& [id, r] : records_) {
    if (r.held_out.valid)
      examples.push_back({Features(r.held_out.nearest, r.held_out.top_score), r.held_out.correct});
    if (r.novel.valid && novel_weight > 0)
      examples.push_back({Features(r.novel.nearest, r.novel.top_score), false, novel_weight});
  }
  model_ = FitPlatt(examples);
}

OpenSetAnswer Calibration::Uncalibrated(const Classification& classification) {
  OpenSetAnswer answer;
  answer.nearest_label = JoinLabels(PredictedLabels(classification));
  answer.label = answer.nearest_label;
  answer.novelty_ratio = std::numeric_limits<double>::infinity();
  if (classification.labels.empty() || classification.nearest.empty()) {
    answer.label = kUnknownLabel;
    answer.rejected = true;
    return answer;
  }
  answer.confidence = classification.labels.front().score;
  return answer;
}

OpenSetAnswer Calibration::Judge(const Classification& classification) const {
  OpenSetAnswer answer = Uncalibrated(classification);
  if (answer.rejected || !fitted_) return answer;
  const double nearest = NoveltySimilarity(classification, config_.novelty_neighbours);
  const double top = classification.labels.front().score;
  answer.calibrated = true;
  answer.confidence = model_.Probability(Features(nearest, top));
  if (novelty_threshold_ > 0) answer.novelty_ratio = nearest / novelty_threshold_;
  answer.rejected = config_.enabled && (answer.novelty_ratio < 1 || top < config_.min_agreement ||
                                        answer.confidence < config_.min_confidence);
  if (answer.rejected) answer.label = kUnknownLabel;
  return answer;
}

}  // namespace affordance::core
