#pragma once
// Open-set answers: the reserved label `unknown` for a query unlike what the knowledge base
// holds, and the thresholds that decide it. The study (Section 3.1) always answers with the
// nearest instances' labels; a robot acting on an answer also needs "I was not taught this".
#include <string>
#include <vector>

#include "core/status.h"

namespace affordance::core {

// The answer for a rejected query; never a label anyone can teach.
inline constexpr const char kUnknownLabel[] = "unknown";
bool IsReservedLabel(const std::string& label);
// InvalidArgument when one of the labels is reserved.
Status CheckTeachableLabels(const std::vector<std::string>& labels);

struct OpenSetConfig {
  bool enabled = true;  // false: every query gets its labels (confidence is still given)
  // Novelty: reject when the nearest instance is less similar than `novelty_factor` times the
  // `novelty_quantile` of the nearest-neighbour similarities inside the base (each stored
  // instance against the others, leave-one-out).
  // "Similarity" here is the mean over the `novelty_neighbours` most similar instances (at most
  // 5, the learner's nearest list).
  int novelty_neighbours = 3;
  // Chosen on the tuning foreign set and the learn crops (docs/EVALUATION.md "Open set").
  double novelty_quantile = 0.03;
  double novelty_factor = 1.0;
  // Hold an answer to the similarities seen among the instances answered the same label set
  // (when there are at least 5 of them) rather than to the whole base's.
  bool per_label_scale = false;
  // Disagreement: reject when the best label holds less than this share of the vote.
  double min_agreement = 0.5;
  // Reject when the calibrated confidence is below this (0: never for this reason).
  double min_confidence = 0.0;
  // Weight of the leave-label-out probes (stand-ins for foreign objects) against the
  // leave-one-out ones in the confidence fit; 1 = equal total weight. 0 (chosen on the tuning
  // set): they look nearer to the base than foreign objects do and only flatten the fit.
  double novel_weight = 0.0;
  // The confidence is the Platt probability (right, for an object of a kind taught) times the
  // probability that the query is of a kind taught at all, a logistic gate in the log novelty
  // ratio measured in the base's own spread, u = log(novelty_ratio) / log(median held-out
  // similarity / novelty threshold) (0 at the threshold, 1 at the base's median):
  // 1 / (1 + exp(-novelty_gate_slope (u - novelty_gate_centre))) (slope 0: no gate). The base's
  // probes cannot fit it (none of them is foreign); chosen on the tuning foreign set
  // (docs/EVALUATION.md "Open set").
  double novelty_gate_slope = 16.0;
  double novelty_gate_centre = 0.05;
  // A query too far for the novelty test keeps its answer when its nearest surface
  // (core/learning/calibration.h) is within the `surface_quantile` of the base's held-out ones.
  // The quantile was chosen on the tuning foreign set; off by default: it keeps every known
  // object answered, but on the held-out foreign set it lets curved foreign objects (tori,
  // ellipsoids) through (docs/EVALUATION.md "Open set").
  bool surface_test = false;
  double surface_quantile = 0.90;

  // InvalidArgument naming the field that is out of range.
  Status Validate() const;
};

// One answer: the predicted label set (or `unknown`) and the probability that it is right.
struct OpenSetAnswer {
  std::string label;          // "a" or "a;b" (several labels), or kUnknownLabel
  std::string nearest_label;  // the label set the learner would have answered
  double confidence = 0;      // calibrated P(nearest_label is right), [0, 1]
  bool rejected = false;
  bool calibrated = false;   // false: fewer than two instances, confidence is the vote share
  double novelty_ratio = 0;  // nearest similarity / the novelty threshold (< 1: too far)
  // Nearest surface distance / its threshold (> 1: unfamiliar surfaces); 0: not tested (the
  // novelty test passed, or the surface test is off).
  double surface_ratio = 0;
};

}  // namespace affordance::core
