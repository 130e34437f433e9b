// Teaching an object's own partial views (core/eval/self_views.h): the viewpoints turn about
// the object's centroid by the given angle at the sensor's range, and a cross-validation
// teaches the views with their object's fold but never tests them.
#include "core/eval/self_views.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/descriptor/shape_descriptor.h"

namespace affordance::core {
namespace {

double DegreesBetween(const Point& a, const Point& b) {
  return std::acos(std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0)) * 180.0 /
         M_PI;
}

TEST(SelfViews, ViewpointsTurnAboutTheCentroidAtTheSensorsRange) {
  // On the optical axis every turn is the whole angle; off it the range is still kept.
  for (const Point& centroid : {Point(0.f, 0.f, 1.f), Point(0.1f, 0.2f, 1.f)}) {
    const Point sensor = Point::Zero();
    for (int v = 0; v < 8; ++v) {
      const Point viewpoint = SelfViewpoint(centroid, v, 30.f);
      EXPECT_NEAR((viewpoint - centroid).norm(), (sensor - centroid).norm(), 1e-5) << v;
      if (centroid.x() == 0.f) {
        EXPECT_NEAR(DegreesBetween(viewpoint - centroid, sensor - centroid), v < 4 ? 30.0 : 60.0,
                    1e-2)
            << v;
      }
    }
    // Views 0/1 turn about the vertical axis (y stays the sensor's), 2/3 about the horizontal
    // one (x stays), each pair to both sides.
    EXPECT_NEAR(SelfViewpoint(centroid, 0, 30.f).y(), 0.f, 1e-5);
    EXPECT_NEAR(SelfViewpoint(centroid, 1, 30.f).y(), 0.f, 1e-5);
    EXPECT_NEAR(SelfViewpoint(centroid, 2, 30.f).x(), 0.f, 1e-5);
    EXPECT_NEAR(SelfViewpoint(centroid, 3, 30.f).x(), 0.f, 1e-5);
  }
  const Point on_axis(0.f, 0.f, 1.f);
  EXPECT_LT(SelfViewpoint(on_axis, 0, 30.f).x() * SelfViewpoint(on_axis, 1, 30.f).x(), 0.f);
  EXPECT_LT(SelfViewpoint(on_axis, 2, 30.f).y() * SelfViewpoint(on_axis, 3, 30.f).y(), 0.f);
}

// The descriptor's length, as the descriptor itself makes it.
std::size_t DescriptorLength() {
  Points points;
  for (int i = 0; i < 200; ++i) points.emplace_back(0.001f * i, 0.0005f * (i % 7), 0.0003f * i);
  return ComputeShapeDescriptor(points, DescriptorConfig{}).size();
}

// A sample whose descriptor is one value everywhere (similarity kDescriptor reads nothing else).
Sample Make(const std::string& path, const std::string& label, float value,
            const std::string& group, bool taught_only) {
  Sample s;
  s.path = path;
  s.labels = {label};
  s.representation.descriptor.assign(DescriptorLength(), value);
  s.group = group;
  s.taught_only = taught_only;
  return s;
}

TEST(SelfViews, CrossValidationTeachesViewsWithTheirObjectAndNeverTestsThem) {
  std::vector<Sample> samples;
  for (int i = 0; i < 10; ++i) {
    const std::string a = "a" + std::to_string(i), b = "b" + std::to_string(i);
    samples.push_back(Make(a, "box", 0.1f + 0.001f * i, a, false));
    samples.push_back(Make(b, "cylinder", 0.9f - 0.001f * i, b, false));
  }
  for (int i = 0; i < 10; ++i) {
    const std::string a = "a" + std::to_string(i), b = "b" + std::to_string(i);
    samples.push_back(Make(a + "#self0", "box", 0.1f + 0.001f * i, a, true));
    samples.push_back(Make(b + "#self0", "cylinder", 0.9f - 0.001f * i, b, true));
  }
  EvalOptions options;
  options.learner.similarity = SimilarityKind::kDescriptor;
  options.open_set.enabled = false;
  const StatusOr<EvalReport> report = CrossValidate(samples, 5, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->n_test, 20) << "only the objects are tested";
  EXPECT_EQ(report->n_train, 5 * (40 - 8)) << "each fold: the objects and views of 4 of 5 folds";
  EXPECT_EQ(report->correct, 20);
  for (const OpenSetOutcome& o : report->outcomes)
    EXPECT_EQ(o.path.find("#self"), std::string::npos) << o.path;
  // The folds are those of the objects alone: a view's object is never tested in a fold that
  // taught the view (the memo-free descriptor similarity would then find a distance of 0).
  EXPECT_EQ(GroupedFolds(samples, 5, 1), [&] {
    std::vector<int> folds =
        GroupedFolds(std::vector<Sample>(samples.begin(), samples.begin() + 20), 5, 1);
    const std::vector<int> first = folds;
    for (int i = 0; i < 20; ++i) folds.push_back(first[i]);
    return folds;
  }());
}

}  // namespace
}  // namespace affordance::core
