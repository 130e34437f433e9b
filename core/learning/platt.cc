#include "core/learning/platt.h"

#include <Eigen/Dense>
#include <cmath>

namespace affordance::core {
namespace {

double Sigmoid(double z) {
  return z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
}

// Cross-entropy against the smoothed targets: what Newton's steps decrease.
double Loss(const std::vector<PlattExample>& examples, const Eigen::Vector2d& theta,
            double target_right, double target_wrong) {
  double loss = 0;
  for (const PlattExample& e : examples) {
    const double z = theta.x() + theta.y() * e.score;
    const double t = e.right ? target_right : target_wrong;
    // -t log p - (1 - t) log(1 - p), written stably: log(1 + e^z) - t z.
    loss += e.weight * ((z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) - t * z);
  }
  return loss;
}

}  // namespace

double PlattModel::Probability(double score) const { return Sigmoid(bias + slope * score); }

PlattModel FitPlatt(const std::vector<PlattExample>& examples) {
  PlattModel model;
  if (examples.empty()) return model;
  double right = 0, wrong = 0;
  for (const PlattExample& e : examples) (e.right ? right : wrong) += e.weight;
  const double target_right = (right + 1) / (right + 2), target_wrong = 1 / (wrong + 2);
  Eigen::Vector2d theta(std::log((right + 1) / (wrong + 1)), 0);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
    for (const PlattExample& e : examples) {
      const Eigen::Vector2d x(1, e.score);
      const double p = Sigmoid(theta.dot(x));
      const double t = e.right ? target_right : target_wrong;
      gradient += e.weight * (p - t) * x;
      hessian += e.weight * std::max(p * (1 - p), 1e-12) * x * x.transpose();
    }
    hessian += 1e-12 * Eigen::Matrix2d::Identity();  // one distinct score: keep it invertible
    Eigen::Vector2d step = hessian.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    const double before = Loss(examples, theta, target_right, target_wrong);
    while (step.norm() > 1e-12 && Loss(examples, theta - step, target_right, target_wrong) > before)
      step /= 2;
    theta -= step;
    if (step.norm() < 1e-9) break;
  }
  model.bias = theta.x();
  model.slope = theta.y();
  return model;
}

}  // namespace affordance::core
