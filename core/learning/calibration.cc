#include "core/learning/calibration.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "core/descriptor/shape_descriptor.h"

namespace affordance::core {
namespace {

constexpr double kMinSpread = 1e-6;  // a base whose instances are all alike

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

// `same_group`: whether another instance is a view of the same object (left out when held out).
ProbeRecord RunProbe(const Learner& learner, const Instance& instance, bool novel, int neighbours,
                     const std::function<bool(InstanceId)>& same_group) {
  const ExcludeFn excluded = [&](const Instance& other) {
    return novel ? SharesLabel(instance, other) : other.id == instance.id || same_group(other.id);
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
  record.predicted = JoinLabels(PredictedLabels(c));
  record.admit_similarity = probe->admit_similarity;
  record.depends = std::move(probe->depends);
  if (!novel) {
    const Learner::SurfaceMatch surface =
        learner.NearestSurface(instance.representation.descriptor, excluded);
    record.surface = surface.distance;
    record.surface_nearest = surface.id;
  }
  return record;
}

}  // namespace

void Calibration::SetGroup(InstanceId id, std::string group) {
  if (group.empty())
    groups_.erase(id);
  else
    groups_[id] = std::move(group);
}

const std::string& Calibration::GroupOf(InstanceId id) const {
  static const std::string kNone;
  const auto it = groups_.find(id);
  return it == groups_.end() ? kNone : it->second;
}

bool Calibration::SameGroup(InstanceId a, InstanceId b) const {
  const std::string& group = GroupOf(a);
  return !group.empty() && group == GroupOf(b);
}

void Calibration::set_config(const OpenSetConfig& config) {
  config_ = config;
  Fit();
}

void Calibration::Probe(const Learner& learner,
                        const std::vector<std::pair<InstanceId, bool>>& which) {
  std::map<InstanceId, const Instance*> by_id;
  for (const auto& instance : learner.instances()) by_id[instance->id] = instance.get();
  for (const auto& [id, novel] : which) {
    // The leave-label-out probes feed the confidence fit only: not run when it ignores them.
    if (novel && config_.novel_weight <= 0) continue;
    const auto it = by_id.find(id);
    if (it == by_id.end()) continue;
    CalibrationRecord& record = records_[id];
    record.id = id;
    (novel ? record.novel : record.held_out) =
        RunProbe(learner, *it->second, novel, config_.novelty_neighbours,
                 [this, id = id](InstanceId other) { return SameGroup(id, other); });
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
  for (InstanceId id : gone) {
    records_.erase(id);
    groups_.erase(id);
  }
  std::map<InstanceId, const Instance*> by_id;
  for (const auto& instance : learner.instances()) by_id[instance->id] = instance.get();
  std::vector<std::pair<InstanceId, bool>> redo;
  for (auto& [id, record] : records_) {
    const auto it = by_id.find(id);
    if (it == by_id.end() || fresh.count(id)) continue;
    bool held_out = !record.held_out.valid || DependsOnAny(record.held_out, gone) ||
                    gone.count(record.held_out.surface_nearest);
    bool novel = DependsOnAny(record.novel, gone);
    for (InstanceId new_id : fresh) {
      const auto n = by_id.find(new_id);
      if (n == by_id.end() || (held_out && novel)) continue;
      // Only a new instance that can enter this probe's shortlist (or vote) can change it.
      const double s = learner.FirstStageSimilarity(it->second->representation, *n->second);
      // A view of the same object is left out of the held-out probe.
      held_out = held_out || (!SameGroup(id, new_id) && s >= record.held_out.admit_similarity);
      if (!SharesLabel(*it->second, *n->second))
        novel = novel || !record.novel.valid || s >= record.novel.admit_similarity;
    }
    if (held_out) redo.emplace_back(id, false);
    if (novel) redo.emplace_back(id, true);
    if (held_out) continue;
    // A new instance outside the group may be the nearest surface now (no probe needed).
    ProbeRecord& kept = record.held_out;
    for (InstanceId new_id : fresh) {
      const auto n = by_id.find(new_id);
      if (n == by_id.end() || SameGroup(id, new_id)) continue;
      const double d = SurfaceDescriptorDistance(it->second->representation.descriptor,
                                                 n->second->representation.descriptor);
      if (d < kept.surface) {
        kept.surface = d;
        kept.surface_nearest = new_id;
      }
    }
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

double Calibration::Score(double nearest, const std::string& labels) const {
  return std::log(std::max(nearest, 1e-12) / ScaleOf(labels).reference);
}

const Calibration::Scale& Calibration::ScaleOf(const std::string& labels) const {
  const auto it = by_label_.find(labels);
  return it == by_label_.end() ? base_ : it->second;
}

double Calibration::novelty_threshold(const std::string& labels) const {
  return ScaleOf(labels).threshold;
}

double Calibration::novelty_spread(const std::string& labels) const {
  const Scale& scale = ScaleOf(labels);
  return scale.threshold > 0 ? std::max(std::log(scale.reference / scale.threshold), kMinSpread)
                             : kMinSpread;
}

void Calibration::Fit() {
  constexpr std::size_t kMinPerLabel = 5;  // fewer held-out answers: the base's scale
  std::vector<double> all;
  std::map<std::string, std::vector<double>> per_label;
  int novel_count = 0;
  for (const auto& [id, r] : records_) {
    if (r.held_out.valid) {
      all.push_back(r.held_out.nearest);
      per_label[r.held_out.predicted].push_back(r.held_out.nearest);
    }
    novel_count += r.novel.valid;
  }
  fitted_ = all.size() >= 2;
  if (!fitted_) return;
  auto scale = [this](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    Scale s;
    s.reference = std::max(values[values.size() / 2], 1e-12);
    const auto at = static_cast<std::size_t>(config_.novelty_quantile * (values.size() - 1));
    s.threshold = config_.novelty_factor * values[at];
    return s;
  };
  base_ = scale(all);
  by_label_.clear();
  if (config_.per_label_scale)
    for (auto& [labels, values] : per_label)
      if (values.size() >= kMinPerLabel) by_label_[labels] = scale(std::move(values));
  std::vector<PlattExample> examples;
  const double novel_weight =
      novel_count ? config_.novel_weight * double(all.size()) / novel_count : 0.0;
  for (const auto& [id, r] : records_) {
    const ProbeRecord& h = r.held_out;
    const ProbeRecord& n = r.novel;
    if (h.valid) examples.push_back({Score(h.nearest, h.predicted), h.correct});
    if (n.valid && novel_weight > 0)
      examples.push_back({Score(n.nearest, n.predicted), false, novel_weight});
  }
  model_ = FitPlatt(examples);
  std::vector<double> surfaces;
  for (const auto& [id, r] : records_)
    if (r.held_out.valid && std::isfinite(r.held_out.surface))
      surfaces.push_back(r.held_out.surface);
  surface_threshold_ = 0;
  surface_spread_ = kMinSpread;
  if (!surfaces.empty()) {
    std::sort(surfaces.begin(), surfaces.end());
    surface_threshold_ =
        surfaces[static_cast<std::size_t>(config_.surface_quantile * (surfaces.size() - 1))];
    const double median = surfaces[surfaces.size() / 2];
    if (median > 0 && surface_threshold_ > median)
      surface_spread_ = std::max(std::log(surface_threshold_ / median), kMinSpread);
  }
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

OpenSetAnswer Calibration::Judge(const Classification& classification,
                                 const std::function<double()>& surface_distance) const {
  OpenSetAnswer answer = Uncalibrated(classification);
  if (answer.rejected || !fitted_) return answer;
  const double nearest = NoveltySimilarity(classification, config_.novelty_neighbours);
  const double top = classification.labels.front().score;
  answer.calibrated = true;
  answer.confidence = model_.Probability(Score(nearest, answer.nearest_label));
  const double threshold = novelty_threshold(answer.nearest_label);
  // Where the query sits in the base's own spread: 0 at the novelty threshold, 1 at the median.
  double u = std::numeric_limits<double>::infinity();
  if (threshold > 0) {
    answer.novelty_ratio = nearest / threshold;
    u = std::log(std::max(answer.novelty_ratio, 1e-300)) / novelty_spread(answer.nearest_label);
  }
  bool novel = answer.novelty_ratio < 1;
  if (novel && config_.surface_test && surface_distance && surface_threshold_ > 0) {
    answer.surface_ratio = surface_distance() / surface_threshold_;
    novel = !(answer.surface_ratio <= 1);
    // Kept by its surfaces: placed by them in their own spread.
    if (!novel) u = std::log(1 / std::max(answer.surface_ratio, 1e-300)) / surface_spread_;
  }
  // The gate (OpenSetConfig), written stably.
  if (threshold > 0 && config_.novelty_gate_slope > 0) {
    const double z = config_.novelty_gate_slope * (u - config_.novelty_gate_centre);
    answer.confidence *= z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
  }
  answer.rejected = config_.enabled && (novel || top < config_.min_agreement ||
                                        answer.confidence < config_.min_confidence);
  if (answer.rejected) answer.label = kUnknownLabel;
  return answer;
}

}  // namespace affordance::core
