#pragma once
// Instance-based learners of Section 3.1 over an in-memory knowledge base: IB1, IB2 (the study's),
// IB3 (Aha et al. 1991) and distance-weighted k-NN.
//
// Teaching is two-phase so that an adapter can make it durable: PlanTeach decides (const), the
// caller persists the plan, then Apply commits it to memory. Thread-safety: const methods may run
// concurrently with each other; PlanTeach/Apply/Remove/Add need external exclusive locking
// against everything else (the server holds a shared_mutex).
//
// Index on demand: a stored instance's kd-tree (Representation::tree, over its cloud) is only
// read by the similarities that align a query onto the instance (ICP, SimilarityIndexed). Add
// therefore leaves it unbuilt by default and the learner builds it, once, the first time such a
// similarity scores that instance (std::call_once per instance: concurrent classifications build
// it once and all see the finished tree). Loading a knowledge base then costs no kd-tree builds
// and instances never aligned keep no tree in memory. Answers are those of eager building: the
// tree is a pure function of the cloud. Outside the learner, read a stored instance's tree only
// through IndexedInstance (the learner writes it at most once, guarded by its once-flag).
#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/descriptor/descriptor_matrix.h"
#include "core/learning/instance.h"
#include "core/learning/open_set.h"
#include "core/similarity/similarity.h"
#include "core/status.h"

namespace affordance::core {

enum class LearnerKind { kIb1, kIb2, kIb3, kKnn };
const char* LearnerKindName(LearnerKind kind);
std::optional<LearnerKind> ParseLearnerKind(const std::string& name);
// Every name ParseLearnerKind accepts, in a fixed order.
std::vector<std::string> LearnerKindNames();

struct LearnerConfig {
  LearnerKind learner = LearnerKind::kKnn;
  SimilarityKind similarity = SimilarityKind::kCascade;
  SimilarityKind rerank = SimilarityKind::kPrimGeomHeuristic;  // kCascade: exact rerank
  int shortlist = 16;                                          // kCascade: descriptor nearest kept
  bool fuse_descriptor = true;    // kCascade: final similarity = descriptor x rerank (else rerank)
  int k = 3;                      // neighbours that vote
  bool distance_weighted = true;  // votes weighted by similarity
  // IB3 confidence levels (Wilson score interval, the convention of Aha et al. 1991):
  double ib3_accept_z = 1.645;  // 90%: accept when accuracy interval is above class frequency
  double ib3_drop_z = 1.150;    // 75%: drop when accuracy interval is below class frequency
  unsigned random_seed = 1;     // IB3's random neighbour when no instance is acceptable
  int threads = 1;              // similarities over the knowledge base in parallel
  SimilarityConfig similarity_config;
};

struct LabelScore {
  std::string label;
  double score = 0;  // in [0, 1]: similarity-weighted share of the voting neighbours
};

struct Neighbour {
  InstanceId id = 0;
  std::vector<std::string> labels;
  double similarity = 0;
};

struct Classification {
  std::vector<LabelScore> labels;  // best first
  std::vector<Neighbour> nearest;  // most similar first (at most max(k, 5))
  // Set by the caller that judges it against the knowledge base's calibration
  // (core/learning/calibration.h); the learner leaves it empty.
  std::optional<OpenSetAnswer> open_set;
};

// The predicted label set of a classification: every label with at least half the vote, or the
// best one when none has (so single-label problems predict their top label). Sorted.
std::vector<std::string> PredictedLabels(const Classification& classification);

struct TeachPlan {
  bool store = false;    // add the new instance
  bool correct = false;  // the knowledge base already classified it right
  std::vector<std::pair<InstanceId, ClassificationRecord>> record_updates;  // IB3
  std::vector<InstanceId> drops;    // IB3: instances whose record is significantly poor
  ClassificationRecord new_record;  // record the new instance starts with
};

using CancelFn = std::function<bool()>;  // returns true when the caller has given up
// Instances a probe leaves out (returns true to skip the instance).
using ExcludeFn = std::function<bool(const Instance&)>;

// A classification against part of the knowledge base, with what it depends on: the open-set
// calibration (core/learning/calibration.h) refits it only when a change can alter it.
struct Probe {
  Classification classification;
  std::vector<InstanceId> depends;  // cascade: the descriptor shortlist; otherwise the nearest
  // A new instance whose FirstStageSimilarity to the query reaches this may change the answer
  // (0 while the shortlist or the vote is not full).
  double admit_similarity = 0;
};

class Learner {
 public:
  explicit Learner(LearnerConfig config);

  const LearnerConfig& config() const { return config_; }
  // Replaces the learner configuration (similarity, k, ...) for later calls.
  void set_config(LearnerConfig config) { config_ = std::move(config); }

  // Decides what teaching (representation, labels) does. force_store stores it regardless.
  StatusOr<TeachPlan> PlanTeach(const Representation& representation,
                                const std::vector<std::string>& labels, bool force_store,
                                const CancelFn& cancelled = {}) const;
  // Commits a plan; `instance` (with its final id) is added when plan.store.
  void Apply(const TeachPlan& plan, Instance instance);
  // The IB3 state Apply(plan, an instance with `labels`) leaves, whatever the plan: what a store
  // commits beside a Teach before the learner applies it.
  struct TeachState {
    std::map<std::vector<std::string>, int> class_counts;
    int taught = 0;
  };
  TeachState StateAfterTeach(const std::vector<std::string>& labels) const;
  // Plan + Apply with the next free id; returns the plan.
  StatusOr<TeachPlan> Teach(const Representation& representation, std::vector<std::string> labels,
                            bool force_store = false);

  // Adds a stored instance as it is (loading a knowledge base). kLazy: its kd-tree, if missing,
  // is built on first use by an indexed similarity; kEager: built now (the baseline of
  // bench/startup, and for callers that want the cost paid up front).
  enum class IndexBuild { kLazy, kEager };
  // An instance with an id already held replaces it.
  void Add(Instance instance, IndexBuild build = IndexBuild::kLazy);
  // Removes by id; false if unknown.
  bool Remove(InstanceId id);
  // Gives an instance loaded without its cloud (a knowledge base loaded for the similarities
  // that read no cloud, storage's LoadAllWithoutClouds) its cloud; its kd-tree is then built on
  // first use as for any instance. Callers that hold the instance (instances(), Find) keep the
  // one they hold. False if the id is unknown.
  bool AttachCloud(InstanceId id, Points cloud);
  // Whether `config` (the learner's own when null) scores with a similarity that reads the
  // instances' clouds (ICP, alone or as the cascade's rerank).
  bool ReadsClouds(const LearnerConfig* config = nullptr) const;
  // Replaces an instance's IB3 record (one another learner sharing the knowledge base decided);
  // false if the id is unknown.
  bool UpdateRecord(InstanceId id, const ClassificationRecord& record);
  // Ids of the instances carrying the label.
  std::vector<InstanceId> IdsWithLabel(const std::string& label) const;

  // FailedPrecondition on an empty knowledge base; Cancelled when cancelled() turns true.
  // `override_config` (if given) replaces similarity/k/learner for this call only.
  StatusOr<Classification> Classify(const Representation& query, const CancelFn& cancelled = {},
                                    const LearnerConfig* override_config = nullptr) const;

  // Classify over the instances `excluded` keeps (all when it is empty); FailedPrecondition
  // when none is left.
  StatusOr<Probe> ProbeExcluding(const Representation& query, const ExcludeFn& excluded) const;
  // The similarity that decides whether `instance` takes part in the query's answer: the
  // descriptor for the cascade (the shortlist), the configured similarity otherwise.
  double FirstStageSimilarity(const Representation& query, const Instance& instance) const;
  // The stored instance (of those `excluded` keeps, all when it is empty) whose surface blocks
  // are nearest to `descriptor` (SurfaceDescriptorDistance): one pass over the descriptor matrix.
  struct SurfaceMatch {
    double distance = std::numeric_limits<double>::infinity();  // none left: infinity, id 0
    InstanceId id = 0;
  };
  SurfaceMatch NearestSurface(const std::vector<float>& descriptor,
                              const ExcludeFn& excluded = {}) const;

  std::size_t size() const { return entries_.size(); }
  // The stored instances in the order they were added; their representation.tree may still be
  // unbuilt (see the header note). A snapshot: shared, immutable instances.
  std::vector<std::shared_ptr<const Instance>> instances() const;
  // The instance with this id, or null.
  std::shared_ptr<const Instance> Find(InstanceId id) const;
  bool Contains(InstanceId id) const { return position_.count(id) != 0; }
  // The index-th instance (in instances() order) with its kd-tree built (building it now if
  // needed). Thread-safe.
  const Instance& IndexedInstance(std::size_t index) const;
  // Instances whose kd-tree is built (diagnostics: memory grows with it).
  std::size_t IndexedCount() const;
  // The current IB3 record of an instance (attempts 0 if unknown).
  ClassificationRecord RecordOf(InstanceId id) const;
  std::map<std::string, int> LabelCounts() const;
  InstanceId next_id() const { return next_id_; }

  // IB3 state that must survive restarts: label sets seen while teaching and their counts.
  const std::map<std::vector<std::string>, int>& class_counts() const { return class_counts_; }
  int taught() const { return taught_; }
  void RestoreState(std::map<std::vector<std::string>, int> class_counts, int taught) {
    class_counts_ = std::move(class_counts);
    taught_ = taught;
  }

 private:
  struct Scored {
    double similarity;
    std::size_t index;
  };
  // `excluded` (may be empty) leaves instances out; `cutoff` (may be null) receives the
  // first-stage similarity an instance needs to be scored (0 when every candidate was).
  StatusOr<std::vector<Scored>> ScoreAll(const Representation& query, const LearnerConfig& config,
                                         const CancelFn& cancelled, const ExcludeFn& excluded = {},
                                         double* cutoff = nullptr) const;
  // The cascade's first stage: the config.shortlist instances (of those `excluded` keeps) with the
  // nearest descriptors, nearest first, scored by the descriptor similarity. Sets *gave_up (and
  // returns nothing) when cancelled() turns true; `cutoff` as for ScoreAll.
  std::vector<Scored> DescriptorShortlist(const Representation& query, const LearnerConfig& config,
                                          const CancelFn& cancelled, const ExcludeFn& excluded,
                                          std::atomic<bool>* gave_up, double* cutoff) const;
  bool Acceptable(std::size_t index) const;
  bool SignificantlyPoor(const std::vector<std::string>& labels,
                         const ClassificationRecord& record) const;
  Classification Vote(const std::vector<Scored>& scored, const LearnerConfig& config) const;
  double ClassFrequency(const std::vector<std::string>& labels) const;

  // The similarities that read the instance's kd-tree (core/similarity/similarity.cc: ICP).
  static bool SimilarityIndexed(SimilarityKind kind);

  LearnerConfig config_;
  // One entry per stored instance, in the order added, and where each id sits. The instance is
  // owned non-const and published as const (instances(), Find); the only later write is its
  // representation.tree, once, under the entry's IndexState (IndexedInstance).
  struct IndexState {
    std::once_flag once;
    std::atomic<bool> built{false};
  };
  struct Entry {
    std::shared_ptr<Instance> instance;
    ClassificationRecord record;  // IB3
    std::unique_ptr<IndexState> index;
  };
  const Instance& At(std::size_t index) const { return *entries_[index].instance; }
  std::vector<Entry> entries_;
  std::unordered_map<InstanceId, std::size_t> position_;  // id -> index into entries_
  DescriptorMatrix descriptors_;                          // row i: the descriptor of entries_[i]
  std::map<std::vector<std::string>, int> class_counts_;  // IB3: label sets seen while teaching
  int taught_ = 0;
  InstanceId next_id_ = 1;
};

}  // namespace affordance::core
