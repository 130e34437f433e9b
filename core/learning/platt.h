#pragma once
// Platt scaling (Platt 1999, with Lin, Lin & Weng's 2007 safeguards): a logistic model
// P(right | x) = 1 / (1 + exp(-(w0 + w . x))) fitted by Newton's method to labelled examples,
// with Platt's smoothed targets ((N+ + 1) / (N+ + 2) for the right ones, 1 / (N- + 2) for the
// wrong ones) so that separable or one-sided examples still give finite weights, and a small
// ridge on w (not w0).
#include <Eigen/Core>
#include <vector>

namespace affordance::core {

struct PlattExample {
  Eigen::Vector2d features;
  bool right = false;
  double weight = 1;  // > 0
};

struct PlattModel {
  double bias = 0;
  Eigen::Vector2d weights = Eigen::Vector2d::Zero();
  double Probability(const Eigen::Vector2d& features) const;
};

// No example -> the uninformed model (probability 0.5).
PlattModel FitPlatt(const std::vector<PlattExample>& examples, double ridge = 1e-3);

}  // namespace affordance::core
