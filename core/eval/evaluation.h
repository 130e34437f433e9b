#pragma once
// `affordance eval`: describe every labelled cloud once, then teach incrementally (in a seeded
// random order, as a service sees them) and classify the held-out ones.
#include <map>
#include <string>
#include <vector>

#include "core/eval/open_set_metrics.h"
#include "core/io/cloud_reader.h"
#include "core/io/manifest.h"
#include "core/learning/learner.h"
#include "core/learning/open_set.h"
#include "core/pipeline/pipeline.h"
#include "core/status.h"

namespace affordance::core {

struct EvalOptions {
  PipelineConfig pipeline;
  LearnerConfig learner;
  OpenSetConfig open_set;  // rejection thresholds; the confidence is fitted per split
  ReadLimits read_limits;
  unsigned seed = 1;  // fold assignment, the study's split and the teaching order
  int threads = 1;    // describing clouds in parallel (similarities use learner.threads)
};

struct LabelStats {
  double precision = 0;
  double recall = 0;
  int support = 0;  // test instances carrying the label
};

// A test answer that was not the true label set (label-set keys as in the confusion matrix).
struct Misclassified {
  std::string path;
  std::string truth, answered;  // answered "unknown" when the open set rejected the object
  double confidence = 0;        // calibrated confidence of the answer
};

struct EvalReport {
  std::string similarity, learner;
  int folds = 1;                // 1 for a train/test run
  int n_train = 0, n_test = 0;  // summed over folds
  int stored = 0;               // instances kept by the learner, summed over folds
  int correct = 0;
  double accuracy = 0;    // predicted label set == true label set
  double describe_s = 0;  // reading + preprocessing + representations
  double train_s = 0, test_s = 0;
  double ms_per_query = 0;
  std::map<std::string, LabelStats> per_label;
  std::map<std::string, std::map<std::string, int>> confusion;  // true set -> predicted set
  std::vector<std::string> skipped;  // files that could not be described, with the reason
  // Open set: every test answer's confidence and fate. A row labelled `unknown` is a foreign
  // object: never taught, right only when rejected.
  std::vector<OpenSetOutcome> outcomes;
  double calibrate_s = 0;  // probing the taught base (leave-one-out, leave-label-out), summed
  std::vector<Misclassified> misclassified;  // in test order (folds one after the other)
};

// A described labelled cloud.
struct Sample {
  std::string path;
  std::vector<std::string> labels;
  Representation representation;
  // Samples that are views of one object (a mesh's renders) share it; "" for none
  // (core/learning/calibration.h: held-out probes leave out the whole group).
  std::string group = {};
  // An extra view made for teaching (core/eval/self_views.h): taught with its group's fold's
  // training objects, never tested.
  bool taught_only = false;
};

// Reads and describes every entry (in parallel); entries that fail are reported in `skipped`.
std::vector<Sample> DescribeAll(const std::vector<ManifestEntry>& entries,
                                const EvalOptions& options, std::vector<std::string>* skipped);

// One teach/test run over already described samples.
EvalReport EvaluateSplit(const std::vector<const Sample*>& train,
                         const std::vector<const Sample*>& test, const EvalOptions& options);
// Stratified fold of every sample (per label set, shuffled with `seed`, dealt round-robin).
std::vector<int> StratifiedFolds(const std::vector<std::vector<std::string>>& label_sets, int folds,
                                 unsigned seed);
// StratifiedFolds over objects: the samples of one group (a mesh's views) share a fold, so no
// fold is tested on views whose siblings it was taught; ungrouped samples fold as
// StratifiedFolds(their label sets) does.
std::vector<int> GroupedFolds(const std::vector<Sample>& samples, int folds, unsigned seed);
// Stratified k-fold cross-validation (k >= 2) over GroupedFolds, folds merged into one report.
StatusOr<EvalReport> CrossValidate(const std::vector<Sample>& samples, int folds,
                                   const EvalOptions& options);
// The study's protocol: per label set a seeded random half for training, the rest for testing.
EvalReport StudySplit(const std::vector<Sample>& samples, const EvalOptions& options);

// How many training instances the learner kept, plainly: "IB2 kept 12 of 48 training instances
// (25%)", per fold on average when the report merges folds.
std::string KeptSummary(const EvalReport& report);
// "12 of 48": instances kept of those taught, per fold on average (one decimal unless whole).
std::string KeptOf(const EvalReport& report);

// Label-set key used in the confusion matrix ("a;b").
std::string LabelSetKey(const std::vector<std::string>& labels);

}  // namespace affordance::core
