#pragma once
// Platt scaling (Platt 1999, with Lin, Lin & Weng's 2007 safeguards): a logistic model
// P(right | x) = 1 / (1 + exp(-(a + b x))) of one score x, fitted by Newton's method with
// backtracking to labelled examples, with Platt's smoothed targets ((N+ + 1) / (N+ + 2) for the
// right ones, 1 / (N- + 2) for the wrong ones) so that separable or one-sided examples still
// give finite parameters.
#include <vector>

namespace affordance::core {

struct PlattExample {
  double score = 0;
  bool right = false;
  double weight = 1;  // > 0
};

struct PlattModel {
  double bias = 0;
  double slope = 0;
  double Probability(double score) const;
};

// No example -> the uninformed model (probability 0.5).
PlattModel FitPlatt(const std::vector<PlattExample>& examples);

}  // namespace affordance::core
