#include "core/eval/open_set_metrics.h"

#include <algorithm>
#include <cmath>

#include "core/learning/open_set.h"

namespace affordance::core {
namespace {

double ExpectedCalibrationError(const std::vector<ReliabilityBin>& bins) {
  int total = 0;
  double error = 0;
  for (const ReliabilityBin& b : bins) {
    total += b.count;
    error += b.count * std::abs(b.accuracy - b.mean_confidence);
  }
  return total ? error / total : 0.0;
}

}  // namespace

bool IsForeign(const std::vector<std::string>& labels) {
  return labels.size() == 1 && IsReservedLabel(labels.front());
}

std::vector<ReliabilityBin> Reliability(const std::vector<OpenSetOutcome>& outcomes, int bins,
                                        bool known_only) {
  std::vector<ReliabilityBin> out(std::max(1, bins));
  for (std::size_t b = 0; b < out.size(); ++b) {
    out[b].low = double(b) / out.size();
    out[b].high = double(b + 1) / out.size();
  }
  for (const OpenSetOutcome& o : outcomes) {
    if (known_only && o.foreign) continue;
    const double c = std::clamp(o.confidence, 0.0, 1.0);
    const auto b = std::min(out.size() - 1, static_cast<std::size_t>(c * out.size()));
    ++out[b].count;
    out[b].mean_confidence += c;
    out[b].accuracy += o.nearest_right;
  }
  for (ReliabilityBin& b : out)
    if (b.count) b.mean_confidence /= b.count, b.accuracy /= b.count;
  return out;
}

std::vector<RiskCoveragePoint> RiskCoverage(const std::vector<OpenSetOutcome>& outcomes) {
  std::vector<OpenSetOutcome> sorted = outcomes;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.confidence > b.confidence; });
  std::vector<RiskCoveragePoint> curve;
  int wrong = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    wrong += !sorted[i].nearest_right;
    if (i + 1 < sorted.size() && sorted[i + 1].confidence == sorted[i].confidence) continue;
    curve.push_back({double(i + 1) / sorted.size(), double(wrong) / (i + 1)});
  }
  return curve;
}

OpenSetMetrics ComputeOpenSetMetrics(const std::vector<OpenSetOutcome>& outcomes, int bins) {
  OpenSetMetrics m;
  int right_known = 0, rejected_known = 0, rejected_foreign = 0;
  std::vector<double> known, foreign;
  for (const OpenSetOutcome& o : outcomes) {
    if (o.foreign) {
      ++m.foreign;
      rejected_foreign += o.rejected;
      foreign.push_back(o.confidence);
    } else {
      ++m.known;
      rejected_known += o.rejected;
      right_known += !o.rejected && o.nearest_right;
      known.push_back(o.confidence);
    }
  }
  if (m.known) m.accuracy_known = double(right_known) / m.known;
  if (m.known) m.rejected_known = double(rejected_known) / m.known;
  if (m.foreign) m.rejected_foreign = double(rejected_foreign) / m.foreign;
  // Mann-Whitney: pairs ordered right, ties half.
  std::sort(foreign.begin(), foreign.end());
  double pairs = 0;
  for (double k : known) {
    const auto below = std::lower_bound(foreign.begin(), foreign.end(), k) - foreign.begin();
    const auto not_above = std::upper_bound(foreign.begin(), foreign.end(), k) - foreign.begin();
    pairs += below + 0.5 * (not_above - below);
  }
  if (!known.empty() && !foreign.empty()) m.auroc = pairs / (double(known.size()) * foreign.size());
  m.ece = ExpectedCalibrationError(Reliability(outcomes, bins));
  m.ece_known = ExpectedCalibrationError(Reliability(outcomes, bins, true));
  return m;
}

}  // namespace affordance::core
