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
};

// fold_of[i] in [0, folds) for every i; taught and asked hold the same objects in the same order.
FoldSplitResult EvaluateAcrossFolds(const std::vector<int>& fold_of, int folds,
                                    const std::vector<Sample>& taught,
                                    const std::vector<Sample>& asked, const EvalOptions& options);

}  // namespace affordance::core
