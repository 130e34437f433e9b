#pragma once
// Cross-validation with different clouds taught and asked: fold f teaches taught[i] for every i
// outside f and asks asked[i] for every i in f (the same objects seen two ways, e.g. clean
// cut-outs taught and crops asked). Each fold teaches in a seeded order (options.seed + f).
#include <map>
#include <string>
#include <vector>

#include "core/eval/evaluation.h"

namespace affordance::core {

struct FoldSplitResult {
  int correct = 0, n = 0;
  double accuracy = 0;
  std::map<std::string, std::map<std::string, int>> confusion;  // true set -> predicted set
  std::vector<OpenSetOutcome> outcomes;  // every asked sample's, folds one after the other
};

// fold_of[i] in [0, folds) for every i; taught and asked hold the same objects in the same order.
// extra_taught[k] (fold extra_fold_of[k]) is taught too by every fold but its own, never asked.
inline FoldSplitResult EvaluateAcrossFolds(const std::vector<int>& fold_of, int folds,
                                           const std::vector<Sample>& taught,
                                           const std::vector<Sample>& asked,
                                           const EvalOptions& options,
                                           const std::vector<int>& extra_fold_of = {},
                                           const std::vector<Sample>& extra_taught = {}) {
  FoldSplitResult result;
  for (int f = 0; f < folds; ++f) {
    std::vector<const Sample*> train, test;
    for (std::size_t i = 0; i < fold_of.size() && i < taught.size() && i < asked.size(); ++i) {
      if (fold_of[i] == f)
        test.push_back(&asked[i]);
      else
        train.push_back(&taught[i]);
    }
    for (std::size_t k = 0; k < extra_fold_of.size() && k < extra_taught.size(); ++k)
      if (extra_fold_of[k] != f) train.push_back(&extra_taught[k]);
    if (test.empty()) continue;
    EvalOptions fold_options = options;
    fold_options.seed = options.seed + static_cast<unsigned>(f);
    const EvalReport part = EvaluateSplit(train, test, fold_options);
    result.correct += part.correct;
    result.n += part.n_test;
    for (const auto& [truth, row] : part.confusion)
      for (const auto& [predicted, count] : row) result.confusion[truth][predicted] += count;
    result.outcomes.insert(result.outcomes.end(), part.outcomes.begin(), part.outcomes.end());
  }
  result.accuracy = result.n ? static_cast<double>(result.correct) / result.n : 0.0;
  return result;
}

}  // namespace affordance::core
