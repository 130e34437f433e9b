#pragma once
// Measures of open-set answers over a test set of known and foreign objects: how many known
// ones keep their right answer, how many foreign ones are rejected, how well the confidence
// separates the two (AUROC) and how well it matches the observed accuracy (expected
// calibration error, reliability diagram, risk-coverage curve; Guo et al. 2017 for ECE,
// Geifman & El-Yaniv 2017 for risk-coverage).
#include <string>
#include <vector>

namespace affordance::core {

// A test row whose label set is exactly {`unknown`}: a foreign object.
bool IsForeign(const std::vector<std::string>& labels);

struct OpenSetOutcome {
  double confidence = 0;  // calibrated P(the learner's label set is right)
  bool foreign = false;
  bool rejected = false;       // answered `unknown`
  bool nearest_right = false;  // the learner's label set is the true one (never for foreign)
  double novelty_ratio = 0;    // nearest similarity / novelty threshold (OpenSetAnswer)
  double agreement = 0;        // vote share of the best label
  std::string path;
  // Nearest surface distance / its threshold (OpenSetAnswer); 0: not tested (surface test off,
  // or the novelty test passed).
  double surface_ratio = 0;
};

struct OpenSetMetrics {
  int known = 0, foreign = 0;
  double accuracy_known = 0;    // known rows answered (not rejected) with the right labels
  double rejected_known = 0;    // share of known rows answered `unknown`
  double rejected_foreign = 0;  // share of foreign rows answered `unknown`
  double auroc = 0;             // P(confidence of a known row > that of a foreign row)
  double ece = 0;               // over every row (a foreign row's answer is never right)
  double ece_known = 0;         // over the known rows only
};

struct ReliabilityBin {
  double low = 0, high = 0;  // confidence range
  int count = 0;
  double mean_confidence = 0, accuracy = 0;
};

struct RiskCoveragePoint {
  double coverage = 0;  // share of rows answered when keeping the most confident ones
  double risk = 0;      // share of those answered wrongly
};

// Equal-width bins over [0, 1]; `known_only` leaves foreign rows out.
std::vector<ReliabilityBin> Reliability(const std::vector<OpenSetOutcome>& outcomes, int bins,
                                        bool known_only = false);
// One point per row, most confident first (ties kept together).
std::vector<RiskCoveragePoint> RiskCoverage(const std::vector<OpenSetOutcome>& outcomes);
OpenSetMetrics ComputeOpenSetMetrics(const std::vector<OpenSetOutcome>& outcomes, int bins = 10);

}  // namespace affordance::core
