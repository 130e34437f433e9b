#include "core/eval/evaluation.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "core/learning/calibration.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void Merge(EvalReport& into, const EvalReport& part) {
  into.n_train += part.n_train;
  into.n_test += part.n_test;
  into.stored += part.stored;
  into.correct += part.correct;
  into.train_s += part.train_s;
  into.test_s += part.test_s;
  into.calibrate_s += part.calibrate_s;
  into.outcomes.insert(into.outcomes.end(), part.outcomes.begin(), part.outcomes.end());
  into.misclassified.insert(into.misclassified.end(), part.misclassified.begin(),
                            part.misclassified.end());
  for (const auto& [truth, row] : part.confusion)
    for (const auto& [predicted, count] : row) into.confusion[truth][predicted] += count;
}

// Per-label precision/recall from the confusion matrix of label sets.
void Finish(EvalReport& report) {
  report.accuracy = report.n_test ? double(report.correct) / report.n_test : 0.0;
  report.ms_per_query = report.n_test ? 1000.0 * report.test_s / report.n_test : 0.0;
  std::map<std::string, int> tp, fp, fn;
  auto split = [](const std::string& key) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start <= key.size()) {
      const std::size_t end = std::min(key.find(';', start), key.size());
      if (end > start) out.push_back(key.substr(start, end - start));
      start = end + 1;
    }
    return out;
  };
  for (const auto& [truth_key, row] : report.confusion) {
    const auto truth = split(truth_key);
    for (const auto& [pred_key, count] : row) {
      const auto pred = split(pred_key);
      for (const auto& l : truth) {
        report.per_label[l].support += count;
        if (std::find(pred.begin(), pred.end(), l) != pred.end())
          tp[l] += count;
        else
          fn[l] += count;
      }
      for (const auto& l : pred)
        if (std::find(truth.begin(), truth.end(), l) == truth.end()) fp[l] += count;
    }
  }
  for (auto& [label, stats] : report.per_label) {
    const int p = tp[label] + fp[label], r = tp[label] + fn[label];
    stats.precision = p ? double(tp[label]) / p : 0.0;
    stats.recall = r ? double(tp[label]) / r : 0.0;
  }
  for (const auto& [label, count] : fp)
    if (!report.per_label.count(label)) report.per_label[label] = {0.0, 0.0, 0};
}

EvalReport EmptyReport(const EvalOptions& options) {
  EvalReport report;
  report.similarity = SimilarityKindName(options.learner.similarity);
  if (options.learner.similarity == SimilarityKind::kCascade)
    report.similarity += std::string("+") + SimilarityKindName(options.learner.rerank);
  report.learner = LearnerKindName(options.learner.learner);
  return report;
}

}  // namespace

std::string KeptOf(const EvalReport& report) {
  const int folds = std::max(report.folds, 1);
  // Whole numbers without decimals, others to one decimal.
  auto number = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, std::abs(x - std::round(x)) < 0.05 ? "%.0f" : "%.1f", x);
    return std::string(text);
  };
  return number(static_cast<double>(report.stored) / folds) + " of " +
         number(static_cast<double>(report.n_train) / folds);
}

std::string KeptSummary(const EvalReport& report) {
  std::string learner = report.learner;
  for (char& c : learner) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const double share = report.n_train > 0 ? 100.0 * report.stored / report.n_train : 0.0;
  char text[200];
  std::snprintf(text, sizeof text, "%s kept %s training instances (%.0f%%)", learner.c_str(),
                KeptOf(report).c_str(), share);
  std::string summary = text;
  if (report.folds > 1) {
    summary += " per fold, on average over " + std::to_string(report.folds) + " folds";
  }
  return summary;
}

std::string LabelSetKey(const std::vector<std::string>& labels) {
  std::string key;
  for (const auto& l : labels) key += (key.empty() ? "" : ";") + l;
  return key.empty() ? "(none)" : key;
}

std::vector<Sample> DescribeAll(const std::vector<ManifestEntry>& entries,
                                const EvalOptions& options, std::vector<std::string>* skipped) {
  std::vector<std::optional<Sample>> described(entries.size());
  std::vector<std::string> errors(entries.size());
  ParallelFor(entries.size(), options.threads, [&](std::size_t i) {
    StatusOr<Cloud> cloud = ReadCloudFile(entries[i].file, options.read_limits);
    if (!cloud.ok()) {
      errors[i] = entries[i].file + ": " + cloud.status().ToString();
      return;
    }
    StatusOr<Representation> rep = Describe(*cloud, options.pipeline);
    if (!rep.ok()) {
      errors[i] = entries[i].file + ": " + rep.status().ToString();
      return;
    }
    described[i] = Sample{entries[i].file, entries[i].labels, std::move(rep).value()};
  });
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (described[i])
      samples.push_back(std::move(*described[i]));
    else if (skipped)
      skipped->push_back(errors[i]);
  }
  return samples;
}

EvalReport EvaluateSplit(const std::vector<const Sample*>& train,
                         const std::vector<const Sample*>& test, const EvalOptions& options) {
  EvalReport report = EmptyReport(options);
  Learner learner(options.learner);
  std::vector<const Sample*> order = train;
  std::mt19937 rng(options.seed);
  std::shuffle(order.begin(), order.end(), rng);
  const auto train_start = Clock::now();
  Calibration calibration(options.open_set);
  int taught = 0;
  for (const Sample* s : order) {
    if (IsForeign(s->labels)) continue;  // foreign objects are never taught
    const InstanceId id = learner.next_id();
    // Teach cannot fail on a described sample with labels.
    const StatusOr<TeachPlan> plan = learner.Teach(s->representation, s->labels);
    if (plan.ok() && plan->store) calibration.SetGroup(id, s->group);
    ++taught;
  }
  report.train_s = SecondsSince(train_start);
  report.n_train = taught;
  report.stored = static_cast<int>(learner.size());
  const auto calibrate_start = Clock::now();
  calibration.Refit(learner);
  report.calibrate_s = SecondsSince(calibrate_start);
  const auto test_start = Clock::now();
  for (const Sample* s : test) {
    StatusOr<Classification> c = learner.Classify(s->representation);
    std::vector<std::string> predicted;
    OpenSetOutcome outcome;
    outcome.foreign = IsForeign(s->labels);
    outcome.path = s->path;
    if (c.ok()) {
      const OpenSetAnswer answer = calibration.Judge(
          *c, [&] { return learner.NearestSurface(s->representation.descriptor).distance; });
      predicted = answer.rejected ? std::vector<std::string>{kUnknownLabel} : PredictedLabels(*c);
      outcome.confidence = answer.confidence;
      outcome.rejected = answer.rejected;
      outcome.novelty_ratio = answer.novelty_ratio;
      outcome.surface_ratio = answer.surface_ratio;
      outcome.agreement = c->labels.empty() ? 0.0 : c->labels.front().score;
      outcome.nearest_right = !outcome.foreign && PredictedLabels(*c) == s->labels;
    }
    report.outcomes.push_back(outcome);
    ++report.confusion[LabelSetKey(s->labels)][LabelSetKey(predicted)];
    if (predicted == s->labels) {
      ++report.correct;
    } else {
      report.misclassified.push_back(
          {s->path, LabelSetKey(s->labels), LabelSetKey(predicted), outcome.confidence});
    }
  }
  report.test_s = SecondsSince(test_start);
  report.n_test = static_cast<int>(test.size());
  Finish(report);
  return report;
}

std::vector<int> StratifiedFolds(const std::vector<std::vector<std::string>>& label_sets, int folds,
                                 unsigned seed) {
  std::map<std::string, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < label_sets.size(); ++i)
    by_class[LabelSetKey(label_sets[i])].push_back(i);
  std::vector<int> fold_of(label_sets.size());
  std::mt19937 rng(seed);
  int next = 0;
  for (auto& [key, indices] : by_class) {
    std::shuffle(indices.begin(), indices.end(), rng);
    for (std::size_t i : indices) fold_of[i] = next++ % folds;
  }
  return fold_of;
}

std::vector<int> GroupedFolds(const std::vector<Sample>& samples, int folds, unsigned seed) {
  std::vector<std::vector<std::string>> unit_labels;  // one per object, in first-seen order
  std::vector<std::size_t> unit_of(samples.size());
  std::map<std::string, std::size_t> group_unit;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string& group = samples[i].group;
    const auto it = group.empty() ? group_unit.end() : group_unit.find(group);
    if (it != group_unit.end()) {
      unit_of[i] = it->second;
      continue;
    }
    unit_of[i] = unit_labels.size();
    if (!group.empty()) group_unit[group] = unit_labels.size();
    unit_labels.push_back(samples[i].labels);
  }
  const std::vector<int> unit_fold = StratifiedFolds(unit_labels, folds, seed);
  std::vector<int> fold_of(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) fold_of[i] = unit_fold[unit_of[i]];
  return fold_of;
}

StatusOr<EvalReport> CrossValidate(const std::vector<Sample>& samples, int folds,
                                   const EvalOptions& options) {
  if (folds < 2) return InvalidArgument("cross-validation needs at least 2 folds");
  if (static_cast<int>(samples.size()) < folds)
    return InvalidArgument("fewer samples (" + std::to_string(samples.size()) + ") than folds");
  const std::vector<int> fold_of = GroupedFolds(samples, folds, options.seed);
  EvalReport report = EmptyReport(options);
  report.folds = folds;
  for (int f = 0; f < folds; ++f) {
    std::vector<const Sample*> train, test;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (fold_of[i] != f)
        train.push_back(&samples[i]);
      else if (!samples[i].taught_only)
        test.push_back(&samples[i]);
    }
    EvalOptions fold_options = options;
    fold_options.seed = options.seed + static_cast<unsigned>(f);
    Merge(report, EvaluateSplit(train, test, fold_options));
  }
  Finish(report);
  return report;
}

EvalReport StudySplit(const std::vector<Sample>& samples, const EvalOptions& options) {
  std::map<std::string, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < samples.size(); ++i)
    by_class[LabelSetKey(samples[i].labels)].push_back(i);
  std::mt19937 rng(options.seed);
  std::vector<const Sample*> train, test;
  for (auto& [key, indices] : by_class) {
    std::shuffle(indices.begin(), indices.end(), rng);
    const std::size_t half = indices.size() / 2;
    for (std::size_t i = 0; i < indices.size(); ++i)
      (i < half ? train : test).push_back(&samples[indices[i]]);
  }
  return EvaluateSplit(train, test, options);
}

}  // namespace affordance::core
