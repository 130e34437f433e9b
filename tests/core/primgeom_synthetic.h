#pragma once
// Noisy samples of known primitives for the PrimGeom tests (points with their true normals).
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/cloud.h"

namespace affordance::core::testing {

struct Sampled {
  Points points;
  Points normals;  // true surface normals (unit), before noise
};

class Sampler {
 public:
  explicit Sampler(unsigned seed, float noise_m = 0.002f) : engine_(seed), noise_(0, noise_m) {}

  float Uniform(float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(engine_);
  }
  Point Noise() { return Point(noise_(engine_), noise_(engine_), noise_(engine_)); }

  // Points on the plane through `origin` spanned by unit u, v (ranges su, sv).
  void Plane(const Point& origin, const Point& u, const Point& v, float su, float sv, int n,
             Sampled* out) {
    const Point normal = u.cross(v).normalized();
    for (int i = 0; i < n; ++i) {
      out->points.push_back(origin + u * Uniform(0, su) + v * Uniform(0, sv) + Noise());
      out->normals.push_back(normal);
    }
  }
  // Whole sphere surface.
  void Sphere(const Point& centre, float r, int n, Sampled* out) {
    for (int i = 0; i < n; ++i) {
      Point d(noise_unit_(engine_), noise_unit_(engine_), noise_unit_(engine_));
      d.normalize();
      out->points.push_back(centre + r * d + Noise());
      out->normals.push_back(d);
    }
  }
  // Cylinder side around axis (point, unit dir), angles in [a0, a1], heights [0, h].
  void Cylinder(const Point& base, const Point& dir, float r, float h, float a0, float a1, int n,
                Sampled* out) {
    const Point u = dir.unitOrthogonal(), v = dir.cross(u);
    for (int i = 0; i < n; ++i) {
      const float a = Uniform(a0, a1);
      const Point radial = std::cos(a) * u + std::sin(a) * v;
      out->points.push_back(base + dir * Uniform(0, h) + r * radial + Noise());
      out->normals.push_back(radial);
    }
  }
  // Cone nappe: apex, unit axis (into the cone), half-angle, heights [h0, h1] from the apex.
  void Cone(const Point& apex, const Point& axis, float half_angle, float h0, float h1, int n,
            Sampled* out) {
    const Point u = axis.unitOrthogonal(), v = axis.cross(u);
    for (int i = 0; i < n; ++i) {
      const float a = Uniform(0, 2 * static_cast<float>(M_PI));
      const float h = Uniform(h0, h1);
      const Point radial = std::cos(a) * u + std::sin(a) * v;
      out->points.push_back(apex + axis * h + radial * (h * std::tan(half_angle)) + Noise());
      out->normals.push_back((radial * std::cos(half_angle) - axis * std::sin(half_angle)));
    }
  }
  // Uniform outliers in a box; random normals.
  void Outliers(const Point& lo, const Point& hi, int n, Sampled* out) {
    for (int i = 0; i < n; ++i) {
      out->points.push_back(
          Point(Uniform(lo.x(), hi.x()), Uniform(lo.y(), hi.y()), Uniform(lo.z(), hi.z())));
      Point d(noise_unit_(engine_), noise_unit_(engine_), noise_unit_(engine_));
      out->normals.push_back(d.normalized());
    }
  }

 private:
  std::mt19937 engine_;
  std::normal_distribution<float> noise_;
  std::normal_distribution<float> noise_unit_{0.f, 1.f};
};

}  // namespace affordance::core::testing
