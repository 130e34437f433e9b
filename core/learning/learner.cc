#include "core/learning/learner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>

#include "core/learning/open_set.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

struct LearnerName {
  LearnerKind kind;
  const char* name;
};
constexpr LearnerName kLearnerNames[] = {
    {LearnerKind::kIb1, "ib1"},
    {LearnerKind::kIb2, "ib2"},
    {LearnerKind::kIb3, "ib3"},
    {LearnerKind::kKnn, "knn"},
};

std::vector<std::string> Normalised(std::vector<std::string> labels) {
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  return labels;
}

// Confidence interval of a proportion p observed over n trials at z (Aha et al. 1991 use this
// Wilson-style interval for both an instance's accuracy and its class frequency).
struct Interval {
  double low, high;
};
Interval ConfidenceInterval(double p, double n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double z2 = z * z;
  const double centre = p + z2 / (2 * n);
  const double spread = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  const double denom = 1 + z2 / n;
  return {(centre - spread) / denom, (centre + spread) / denom};
}

}  // namespace

const char* LearnerKindName(LearnerKind kind) {
  for (const auto& k : kLearnerNames)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::vector<std::string> LearnerKindNames() {
  std::vector<std::string> names;
  for (const auto& k : kLearnerNames) names.emplace_back(k.name);
  return names;
}

std::optional<LearnerKind> ParseLearnerKind(const std::string& name) {
  for (const auto& k : kLearnerNames)
    if (name == k.name) return k.kind;
  return std::nullopt;
}

Learner::Learner(LearnerConfig config) : config_(std::move(config)) {}

ClassificationRecord Learner::RecordOf(InstanceId id) const {
  const auto it = position_.find(id);
  return it == position_.end() ? ClassificationRecord{} : entries_[it->second].record;
}

std::vector<std::shared_ptr<const Instance>> Learner::instances() const {
  std::vector<std::shared_ptr<const Instance>> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) out.push_back(e.instance);
  return out;
}

std::shared_ptr<const Instance> Learner::Find(InstanceId id) const {
  const auto it = position_.find(id);
  return it == position_.end() ? nullptr : entries_[it->second].instance;
}

double Learner::ClassFrequency(const std::vector<std::string>& labels) const {
  if (taught_ <= 0) return 0;
  const auto it = class_counts_.find(labels);
  return it == class_counts_.end() ? 0.0 : double(it->second) / taught_;
}

bool Learner::Acceptable(std::size_t index) const {
  // IB3: accuracy interval entirely above the class-frequency interval (accept level).
  const ClassificationRecord& r = entries_[index].record;
  if (r.attempts <= 0) return false;
  const double z = config_.ib3_accept_z;
  const Interval accuracy = ConfidenceInterval(double(r.successes) / r.attempts, r.attempts, z);
  const Interval frequency = ConfidenceInterval(ClassFrequency(At(index).labels), taught_, z);
  return accuracy.low > frequency.high;
}

bool Learner::SignificantlyPoor(const std::vector<std::string>& labels,
                                const ClassificationRecord& r) const {
  // IB3: accuracy interval entirely below the class-frequency interval (drop level).
  if (r.attempts <= 0) return false;
  const double z = config_.ib3_drop_z;
  const Interval accuracy = ConfidenceInterval(double(r.successes) / r.attempts, r.attempts, z);
  const Interval frequency = ConfidenceInterval(ClassFrequency(labels), taught_, z);
  return accuracy.high < frequency.low;
}

std::vector<Learner::Scored> Learner::DescriptorShortlist(
    const Representation& query, const LearnerConfig& config, const CancelFn& cancelled,
    const ExcludeFn& excluded, std::atomic<bool>* gave_up, double* cutoff) const {
  // Every row's distance, in chunks of rows handed to the threads.
  constexpr std::size_t kChunkBlocks = 1024;
  const std::size_t blocks = descriptors_.blocks();
  std::vector<float> distance(descriptors_.size());
  ParallelFor((blocks + kChunkBlocks - 1) / kChunkBlocks, config.threads, [&](std::size_t c) {
    if (gave_up->load(std::memory_order_relaxed)) return;
    if (cancelled && cancelled()) {
      *gave_up = true;
      return;
    }
    descriptors_.Distances(query.descriptor, c * kChunkBlocks,
                           std::min(blocks, (c + 1) * kChunkBlocks), distance.data());
  });
  if (*gave_up) return {};
  // The `keep` nearest rows (a non-finite distance is the farthest; ties: the earlier row),
  // selected through a heap whose front is the farthest kept.
  const float inf = std::numeric_limits<float>::infinity();
  for (float& d : distance)
    if (!std::isfinite(d)) d = inf;
  const auto nearer = [&distance](std::size_t a, std::size_t b) {
    return distance[a] < distance[b] || (distance[a] == distance[b] && a < b);
  };
  const std::size_t keep = static_cast<std::size_t>(std::max(1, config.shortlist));
  std::vector<std::size_t> heap;
  heap.reserve(keep);
  std::size_t candidates = 0;
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (excluded && excluded(At(i))) continue;
    ++candidates;
    if (heap.size() < keep) {
      heap.push_back(i);
      std::push_heap(heap.begin(), heap.end(), nearer);
    } else if (nearer(i, heap.front())) {
      std::pop_heap(heap.begin(), heap.end(), nearer);
      heap.back() = i;
      std::push_heap(heap.begin(), heap.end(), nearer);
    }
  }
  std::sort_heap(heap.begin(), heap.end(), nearer);
  std::vector<Scored> out;
  out.reserve(heap.size());
  for (std::size_t i : heap)
    out.push_back({DescriptorSimilarity(distance[i], config.similarity_config), i});
  if (cutoff && heap.size() < candidates) *cutoff = out.back().similarity;
  return out;
}

StatusOr<std::vector<Learner::Scored>> Learner::ScoreAll(const Representation& query,
                                                         const LearnerConfig& config,
                                                         const CancelFn& cancelled,
                                                         const ExcludeFn& excluded,
                                                         double* cutoff) const {
  std::vector<Scored> scored;
  if (cutoff) *cutoff = 0;
  std::atomic<bool> gave_up{false};
  auto score_indices = [&](const std::vector<std::size_t>& indices, SimilarityKind kind) {
    std::vector<Scored> out(indices.size());
    const bool indexed = SimilarityIndexed(kind);
    ParallelFor(indices.size(), config.threads, [&](std::size_t i) {
      if (gave_up.load(std::memory_order_relaxed)) return;
      if (cancelled && (i % 8 == 0) && cancelled()) {
        gave_up = true;
        return;
      }
      const std::size_t index = indices[i];
      const Instance& instance = indexed ? IndexedInstance(index) : At(index);
      out[i] = {Similarity(kind, query, instance.representation, config.similarity_config), index};
    });
    return out;
  };
  if (config.similarity == SimilarityKind::kCascade) {
    // Descriptor shortlist, then the exact similarity on it.
    const std::vector<Scored> coarse =
        DescriptorShortlist(query, config, cancelled, excluded, &gave_up, cutoff);
    if (gave_up) return Cancelled("classification cancelled");
    std::vector<std::size_t> shortlist;
    for (const Scored& s : coarse) shortlist.push_back(s.index);
    if (config.rerank == SimilarityKind::kCascade || config.rerank == SimilarityKind::kDescriptor) {
      scored = coarse;
    } else {
      scored = score_indices(shortlist, config.rerank);
      if (config.fuse_descriptor)
        for (std::size_t i = 0; i < scored.size(); ++i)
          scored[i].similarity *= coarse[i].similarity;
    }
  } else {
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (!excluded || !excluded(At(i))) all.push_back(i);
    scored = score_indices(all, config.similarity);
  }
  if (gave_up) return Cancelled("classification cancelled");
  std::stable_sort(scored.begin(), scored.end(), [&](const Scored& a, const Scored& b) {
    if (a.similarity != b.similarity) return a.similarity > b.similarity;
    return At(a.index).id < At(b.index).id;
  });
  return scored;
}

Classification Learner::Vote(const std::vector<Scored>& scored, const LearnerConfig& config) const {
  Classification result;
  std::vector<Scored> voters;
  if (config.learner == LearnerKind::kIb3) {
    // IB3 classifies with acceptable instances only; all of them if none is acceptable yet.
    for (const Scored& s : scored)
      if (Acceptable(s.index)) voters.push_back(s);
    if (voters.empty()) voters = scored;
  } else {
    voters = scored;
  }
  const std::size_t k = std::min<std::size_t>(voters.size(), std::max(1, config.k));
  std::map<std::string, double> votes;
  double total = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double w = config.distance_weighted ? std::max(voters[i].similarity, 1e-12) : 1.0;
    total += w;
    for (const std::string& label : At(voters[i].index).labels) votes[label] += w;
  }
  for (const auto& [label, w] : votes) result.labels.push_back({label, total > 0 ? w / total : 0});
  std::stable_sort(result.labels.begin(), result.labels.end(),
                   [](const LabelScore& a, const LabelScore& b) { return a.score > b.score; });
  const std::size_t shown = std::min<std::size_t>(scored.size(), std::max<std::size_t>(k, 5));
  for (std::size_t i = 0; i < shown; ++i) {
    const Instance& inst = At(scored[i].index);
    result.nearest.push_back({inst.id, inst.labels, scored[i].similarity});
  }
  return result;
}

std::vector<std::string> PredictedLabels(const Classification& c) {
  std::vector<std::string> out;
  for (const LabelScore& l : c.labels)
    if (l.score >= 0.5) out.push_back(l.label);
  if (out.empty() && !c.labels.empty()) out.push_back(c.labels.front().label);
  std::sort(out.begin(), out.end());
  return out;
}

StatusOr<Classification> Learner::Classify(const Representation& query, const CancelFn& cancelled,
                                           const LearnerConfig* override_config) const {
  const LearnerConfig& config = override_config ? *override_config : config_;
  if (entries_.empty()) return FailedPrecondition("the knowledge base is empty: teach first");
  StatusOr<std::vector<Scored>> scored = ScoreAll(query, config, cancelled);
  if (!scored.ok()) return scored.status();
  return Vote(*scored, config);
}

StatusOr<TeachPlan> Learner::PlanTeach(const Representation& representation,
                                       const std::vector<std::string>& raw_labels, bool force_store,
                                       const CancelFn& cancelled) const {
  const std::vector<std::string> labels = Normalised(raw_labels);
  if (labels.empty()) return InvalidArgument("an instance needs at least one label");
  for (const std::string& l : labels)
    if (l.empty()) return InvalidArgument("labels must not be empty strings");
  AFF_RETURN_IF_ERROR(CheckTeachableLabels(labels));
  TeachPlan plan;
  if (entries_.empty() || config_.learner == LearnerKind::kIb1 ||
      config_.learner == LearnerKind::kKnn) {
    // The first instance is always kept; IB1 (Algorithm 3.1) and k-NN keep every instance, so
    // no similarity is computed (plan.correct stays false: not evaluated).
    plan.store = true;
    return plan;
  }
  StatusOr<std::vector<Scored>> scored_or = ScoreAll(representation, config_, cancelled);
  if (!scored_or.ok()) return scored_or.status();
  const std::vector<Scored>& scored = *scored_or;

  switch (config_.learner) {
    case LearnerKind::kIb1:
    case LearnerKind::kKnn:
      break;                 // handled above
    case LearnerKind::kIb2:  // Algorithm 3.2: store the misclassified only
      plan.correct = At(scored.front().index).labels == labels;
      plan.store = !plan.correct;
      break;
    case LearnerKind::kIb3: {  // Algorithm 3.3
      std::size_t chosen = scored.size();
      for (std::size_t i = 0; i < scored.size(); ++i)
        if (Acceptable(scored[i].index)) {
          chosen = i;
          break;
        }
      if (chosen == scored.size()) {
        // No acceptable instance: the i-th most similar, i random (seeded, reproducible).
        std::mt19937 rng(config_.random_seed + static_cast<unsigned>(taught_));
        chosen = std::uniform_int_distribution<std::size_t>(0, scored.size() - 1)(rng);
      }
      const double chosen_similarity = scored[chosen].similarity;
      plan.correct = At(scored[chosen].index).labels == labels;
      plan.store = !plan.correct;
      // Records of all instances at least as similar as the chosen one are updated; those
      // significantly poor are dropped. Class frequencies include the new instance.
      for (const Scored& s : scored) {
        if (s.similarity < chosen_similarity) continue;
        const Instance& y = At(s.index);
        ClassificationRecord r = entries_[s.index].record;
        ++r.attempts;
        if (y.labels == labels) ++r.successes;
        plan.record_updates.emplace_back(y.id, r);
        if (SignificantlyPoor(y.labels, r)) plan.drops.push_back(y.id);
      }
      break;
    }
  }
  if (force_store) plan.store = true;
  return plan;
}

void Learner::Apply(const TeachPlan& plan, Instance instance) {
  instance.labels = Normalised(std::move(instance.labels));
  ++taught_;
  ++class_counts_[instance.labels];
  for (const auto& [id, record] : plan.record_updates) {
    const auto it = position_.find(id);
    if (it != position_.end()) entries_[it->second].record = record;
  }
  for (InstanceId id : plan.drops) Remove(id);
  if (plan.store) {
    instance.record = plan.new_record;
    Add(std::move(instance));
  }
}

Learner::TeachState Learner::StateAfterTeach(const std::vector<std::string>& labels) const {
  TeachState state{class_counts_, taught_ + 1};
  ++state.class_counts[Normalised(labels)];
  return state;
}

StatusOr<TeachPlan> Learner::Teach(const Representation& representation,
                                   std::vector<std::string> labels, bool force_store) {
  StatusOr<TeachPlan> plan = PlanTeach(representation, labels, force_store);
  if (!plan.ok()) return plan;
  Instance instance;
  instance.id = next_id_;
  instance.labels = std::move(labels);
  instance.representation = representation;
  Apply(*plan, std::move(instance));
  return plan;
}

StatusOr<Probe> Learner::ProbeExcluding(const Representation& query,
                                        const ExcludeFn& excluded) const {
  double cutoff = 0;
  StatusOr<std::vector<Scored>> scored = ScoreAll(query, config_, {}, excluded, &cutoff);
  if (!scored.ok()) return scored.status();
  if (scored->empty()) return FailedPrecondition("no instance left to compare with");
  Probe probe;
  probe.classification = Vote(*scored, config_);
  // The answer reads the k voters and the nearest list (max(k, 5)).
  const std::size_t k = std::min<std::size_t>(scored->size(), std::max(5, config_.k));
  if (config_.similarity == SimilarityKind::kCascade) {
    for (const Scored& s : *scored) probe.depends.push_back(At(s.index).id);
    probe.admit_similarity = cutoff;
  } else {
    for (std::size_t i = 0; i < k; ++i) probe.depends.push_back(At((*scored)[i].index).id);
    if (scored->size() > k) probe.admit_similarity = (*scored)[k - 1].similarity;
  }
  return probe;
}

double Learner::FirstStageSimilarity(const Representation& query, const Instance& instance) const {
  const SimilarityKind kind = config_.similarity == SimilarityKind::kCascade
                                  ? SimilarityKind::kDescriptor
                                  : config_.similarity;
  // An aligning similarity needs the instance's kd-tree; without one, admit (recompute).
  if (SimilarityIndexed(kind) && !instance.representation.tree) return 1.0;
  return Similarity(kind, query, instance.representation, config_.similarity_config);
}

Learner::SurfaceMatch Learner::NearestSurface(const std::vector<float>& descriptor,
                                              const ExcludeFn& excluded) const {
  std::vector<float> distance(descriptors_.size());
  descriptors_.SurfaceDistances(descriptor, distance.data());
  SurfaceMatch best;
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (!(distance[i] < best.distance) || (excluded && excluded(At(i)))) continue;
    best = {distance[i], At(i).id};
  }
  return best;
}

bool Learner::SimilarityIndexed(SimilarityKind kind) { return kind == SimilarityKind::kIcp; }

const Instance& Learner::IndexedInstance(std::size_t index) const {
  const Entry& entry = entries_[index];
  Instance& instance = *entry.instance;  // owned non-const; written only here, once
  IndexState& state = *entry.index;
  std::call_once(state.once, [&instance, &state] {
    if (!instance.representation.tree) instance.representation.BuildIndex();
    state.built.store(true, std::memory_order_release);
  });
  return instance;
}

std::size_t Learner::IndexedCount() const {
  std::size_t built = 0;
  for (const Entry& e : entries_) built += e.index->built.load(std::memory_order_acquire);
  return built;
}

void Learner::Add(Instance instance, IndexBuild build) {
  instance.labels = Normalised(std::move(instance.labels));
  if (build == IndexBuild::kEager && !instance.representation.tree)
    instance.representation.BuildIndex();
  auto state = std::make_unique<IndexState>();
  if (instance.representation.tree) {  // nothing left to build: mark the once-flag done
    std::call_once(state->once, [] {});
    state->built = true;
  }
  next_id_ = std::max(next_id_, instance.id + 1);
  Remove(instance.id);  // ids are unique: an id already held is replaced
  position_[instance.id] = entries_.size();
  descriptors_.Append(instance.representation.descriptor);
  ClassificationRecord record = instance.record;
  entries_.push_back({std::make_shared<Instance>(std::move(instance)), record, std::move(state)});
}

bool Learner::Remove(InstanceId id) {
  const auto it = position_.find(id);
  if (it == position_.end()) return false;
  const std::size_t at = it->second;
  position_.erase(it);
  entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(at));
  descriptors_.Erase(at);
  for (std::size_t i = at; i < entries_.size(); ++i) position_[entries_[i].instance->id] = i;
  return true;
}

bool Learner::AttachCloud(InstanceId id, Points cloud) {
  const auto it = position_.find(id);
  if (it == position_.end()) return false;
  Entry& entry = entries_[it->second];
  // Written in place when no caller holds the instance, else into a copy that replaces it.
  if (entry.instance.use_count() > 1) entry.instance = std::make_shared<Instance>(*entry.instance);
  entry.instance->representation.cloud = std::move(cloud);
  entry.instance->representation.tree.reset();
  entry.index = std::make_unique<IndexState>();  // the tree, over the new cloud, is built on use
  return true;
}

bool Learner::ReadsClouds(const LearnerConfig* config) const {
  const LearnerConfig& c = config ? *config : config_;
  return SimilarityIndexed(c.similarity) ||
         (c.similarity == SimilarityKind::kCascade && SimilarityIndexed(c.rerank));
}

bool Learner::UpdateRecord(InstanceId id, const ClassificationRecord& record) {
  const auto it = position_.find(id);
  if (it == position_.end()) return false;
  entries_[it->second].record = record;
  return true;
}

std::vector<InstanceId> Learner::IdsWithLabel(const std::string& label) const {
  std::vector<InstanceId> ids;
  for (const Entry& e : entries_)
    if (std::find(e.instance->labels.begin(), e.instance->labels.end(), label) !=
        e.instance->labels.end())
      ids.push_back(e.instance->id);
  return ids;
}

std::map<std::string, int> Learner::LabelCounts() const {
  std::map<std::string, int> counts;
  for (const Entry& e : entries_)
    for (const std::string& l : e.instance->labels) ++counts[l];
  return counts;
}

}  // namespace affordance::core
