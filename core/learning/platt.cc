#include "core/learning/platt.h"

#include <Eigen/Dense>
#include <cmath>

namespace affordance::core {
namespace {

double Sigmoid(double z) {
  return z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
}

// Cross-entropy against the smoothed targets plus the ridge: what Newton's steps decrease.
double Loss(const std::vector<PlattExample>& examples, const Eigen::Vector3d& theta,
            double target_right, double target_wrong, double ridge) {
  double loss = 0.5 * ridge * theta.tail<2>().squaredNorm();
  for (const PlattExample& e : examples) {
    const double z = theta.dot(Eigen::Vector3d(1, e.features.x(), e.features.y()));
    const double t = e.right ? target_right : target_wrong;
    // -t log p - (1 - t) log(1 - p), written stably: log(1 + e^z) - t z.
    loss += e.weight * ((z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) - t * z);
  }
  return loss;
}

}  // namespace

double PlattModel::Probability(const Eigen::Vector2d& features) const {
  return Sigmoid(bias + weights.dot(features));
}

PlattModel FitPlatt(const std::vector<PlattExample>& examples, double ridge) {
  PlattModel model;
  if (examples.empty()) return model;
  double right = 0, wrong = 0;
  for (const PlattExample& e : examples) (e.right ? right : wrong) += e.weight;
  const double target_right = (right + 1) / (right + 2), target_wrong = 1 / (wrong + 2);
  model.bias = std::log((right + 1) / (wrong + 1));
  Eigen::Vector3d theta(model.bias, 0, 0);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
    for (const PlattExample& e : examples) {
      const Eigen::Vector3d x(1, e.features.x(), e.features.y());
      const double p = Sigmoid(theta.dot(x));
      const double t = e.right ? target_right : target_wrong;
      gradient += e.weight * (p - t) * x;
      hessian += e.weight * std::max(p * (1 - p), 1e-12) * x * x.transpose();
    }
    gradient.tail<2>() += ridge * theta.tail<2>();
    hessian.bottomRightCorner<2, 2>() += ridge * Eigen::Matrix2d::Identity();
    Eigen::Vector3d step = hessian.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    // Backtracking: halve the Newton step until the loss does not grow.
    const double before = Loss(examples, theta, target_right, target_wrong, ridge);
    while (step.norm() > 1e-12 &&
           Loss(examples, theta - step, target_right, target_wrong, ridge) > before)
      step /= 2;
    theta -= step;
    if (step.norm() < 1e-9) break;
  }
  model.bias = theta.x();
  model.weights = theta.tail<2>();
  return model;
}

}  // namespace affordance::core
