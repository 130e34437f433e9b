#pragma once
// The knowledge base's own calibration of its answers, for open-set rejection and confidence.
//
// Every stored instance is probed twice against the rest of the base:
//  - held out (leave-one-out): against every other instance. Its nearest similarity tells what
//    "near" means inside this base (the novelty threshold is a low quantile of them), and
//    whether the answer was right is a labelled example for the confidence.
//  - novel (leave-label-out): against the instances that share none of its labels, which is how
//    an object of a class the base was never taught looks to it: always a wrong answer. Run only
//    when OpenSetConfig::novel_weight > 0 (the confidence fit is all they feed).
// A Platt model over log(nearest similarity / median held-out nearest similarity) is fitted to
// them (core/learning/platt.h; the novel ones weighted by OpenSetConfig::novel_weight), so the
// confidence of an answer is the probability that it is right, fitted on the knowledge base
// itself, times a gate in the novelty ratio: the probability that the query is of a kind taught
// at all, which the base's own instances cannot show (OpenSetConfig::novelty_gate_slope). The vote
// share is no input of it: a leave-label-out probe always agrees (only other classes are left),
// which would teach the model that agreement means a wrong answer; disagreement rejects by its own
// threshold instead.
//
// With OpenSetConfig::surface_test on (off by default: it lets curved foreign objects through,
// docs/EVALUATION.md "Open set"), a query the novelty test finds too far is rejected only when
// its surfaces are unfamiliar too: the held-out probe also records the distance of the instance's
// surface blocks (descriptor_layout::WeightedSurfaceDistance) to the nearest other one, and a
// query whose nearest surface is within the surface_quantile of those keeps its answer. An odd
// member of a taught class (an unusual size or outline) still has its class's kind of surfaces,
// and many foreign objects do not (cones, pyramids), though some do (tori, ellipsoids are curved
// like cylinders). The confidence's gate then places such a query by
// its surfaces: log(threshold / its surface distance) / log(threshold / the median one).
//
// Instances that are views of one object (the renders of one mesh) share a group, and the
// held-out probe leaves out the instance's whole group: its sibling views are near-duplicates
// that no new object resembles as closely, so probing against them would make "near" far too
// tight (a base taught from renders would reject most real objects). Instances without a group
// are a group of their own.
//
// Kept up to date cheaply: a probe records what its answer depends on (Learner::Probe); after
// a change only the probes a new instance can enter, or that relied on a removed one, are
// redone, then the Platt model (three parameters) is refitted.
//
// Not thread-safe for writes: change it under the same exclusive lock as the learner.
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/learning/learner.h"
#include "core/learning/open_set.h"
#include "core/learning/platt.h"

namespace affordance::core {

struct ProbeRecord {
  bool valid = false;           // false: nothing was left to compare with
  double nearest = 0;           // similarity of the nearest instance
  double top_score = 0;         // vote share of the best label
  bool correct = false;         // the predicted label set was the instance's own
  std::string predicted;        // that label set, joined with ';'
  double admit_similarity = 0;  // see Probe
  std::vector<InstanceId> depends;
  // Held-out probes: the surface distance to the nearest instance outside the group, and which
  // one it is (infinity and 0 when none is left).
  double surface = std::numeric_limits<double>::infinity();
  InstanceId surface_nearest = 0;
};

struct CalibrationRecord {
  InstanceId id = 0;
  ProbeRecord held_out;  // leave-one-out
  ProbeRecord novel;     // leave-label-out
};

// Mean similarity of the `neighbours` most similar instances of a classification.
double NoveltySimilarity(const Classification& classification, int neighbours);

class Calibration {
 public:
  explicit Calibration(OpenSetConfig config = {}) : config_(config) {}
  const OpenSetConfig& config() const { return config_; }
  void set_config(const OpenSetConfig& config);

  // The group of an instance (empty: none); give it before the instance is probed (Refit,
  // Update, Restore). Forgotten with the instance (Update's `removed`).
  void SetGroup(InstanceId id, std::string group);
  // "" when the instance has no group.
  const std::string& GroupOf(InstanceId id) const;

  // Probes every instance anew (threads: learner.config().threads).
  void Refit(const Learner& learner);
  // After the learner gained `added` and lost `removed` instances.
  void Update(const Learner& learner, const std::vector<InstanceId>& added,
              const std::vector<InstanceId>& removed);
  // Restores persisted records: those of instances the learner no longer holds are dropped,
  // instances without one are probed, then the model is refitted.
  void Restore(const Learner& learner, std::vector<CalibrationRecord> records);

  // The open-set answer for a classification made by the same learner with its configuration.
  // `surface_distance` gives the query's nearest surface in the base (Learner::NearestSurface);
  // it is called only when the novelty test fails. Without it the novelty test alone decides.
  OpenSetAnswer Judge(const Classification& classification,
                      const std::function<double()>& surface_distance = {}) const;
  // The answer without a calibration: the learner's labels, confidence = the best vote share.
  static OpenSetAnswer Uncalibrated(const Classification& classification);

  const std::map<InstanceId, CalibrationRecord>& records() const { return records_; }
  const PlattModel& model() const { return model_; }
  // The threshold a query answered `labels` ("a;b") is held to: that of the instances whose
  // held-out answer was the same label set when there are enough of them, else the base's.
  double novelty_threshold(const std::string& labels = {}) const;
  // log(median held-out similarity / novelty threshold) of the same scale (at least 1e-6):
  // the unit of the confidence's gate (OpenSetConfig::novelty_gate_slope).
  double novelty_spread(const std::string& labels = {}) const;
  // The surface_quantile of the held-out surface distances (0 before a fit).
  double surface_threshold() const { return surface_threshold_; }
  // Records redone since construction (diagnostics: the cost of keeping it up to date).
  long probes_run() const { return probes_run_; }

 private:
  void Probe(const Learner& learner, const std::vector<std::pair<InstanceId, bool>>& which);
  // What "near" means for answers of one label set (or the whole base).
  struct Scale {
    double reference = 1;  // median held-out similarity
    double threshold = 0;  // novelty_factor x novelty_quantile of them
  };
  void Fit();
  const Scale& ScaleOf(const std::string& labels) const;
  double Score(double nearest, const std::string& labels) const;

  bool SameGroup(InstanceId a, InstanceId b) const;

  OpenSetConfig config_;
  std::unordered_map<InstanceId, std::string> groups_;  // instances with a group only
  std::map<InstanceId, CalibrationRecord> records_;
  PlattModel model_;
  Scale base_;
  std::map<std::string, Scale> by_label_;  // label sets with enough held-out answers
  double surface_threshold_ = 0;
  double surface_spread_ = 1e-6;  // log(surface_threshold_ / median held-out surface distance)
  bool fitted_ = false;
  long probes_run_ = 0;
};

}  // namespace affordance::core
