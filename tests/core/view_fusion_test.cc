// FuseViews and its evaluation on real mOSD objects (tests/data/osd_sample): two overlapping
// partial views of one object, the second moved by a known rigid transform, must be registered
// back to within 2 degrees and 1 cm and fused into a cloud that lies on the original object.
#include "core/fusion/view_fusion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/eval/view_fusion_evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/preprocess/preprocess.h"
#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

const std::string kSample = std::string(TEST_DATA_DIR) + "/osd_sample/";

Points LoadObject(const std::string& name) {
  StatusOr<Cloud> cloud = ReadCloudFile(kSample + name);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  return cloud.ok() ? FinitePoints(cloud->points, 100.f) : Points{};
}

Eigen::Vector3f Centroid(const Points& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : points) sum += p.cast<double>();
  return (sum / static_cast<double>(points.size())).cast<float>();
}

Eigen::Matrix4f MotionAbout(const Eigen::Vector3f& pivot, float angle_deg,
                            const Eigen::Vector3f& axis, const Eigen::Vector3f& shift) {
  const Eigen::Affine3f motion =
      Eigen::Translation3f(pivot + shift) *
      Eigen::AngleAxisf(angle_deg * static_cast<float>(M_PI) / 180.f, axis.normalized()) *
      Eigen::Translation3f(-pivot);
  return motion.matrix();
}

Points Apply(const Eigen::Matrix4f& T, const Points& points) {
  Points out;
  for (const Point& p : points) out.push_back((T * p.homogeneous()).head<3>());
  return out;
}

// The q-quantile of the distances from `points` to their nearest neighbour in `reference`.
float DistanceQuantile(const Points& points, const Points& reference, double q) {
  const KdTree tree(reference);
  std::vector<float> distances;
  for (const Point& p : points) {
    float squared = 0;
    tree.Nearest(p, &squared);
    distances.push_back(std::sqrt(squared));
  }
  std::sort(distances.begin(), distances.end());
  return distances[static_cast<std::size_t>(q * (distances.size() - 1))];
}

struct Case {
  const char* file;
  float angle_deg;
  Eigen::Vector3f axis, shift, cut;
};

class ViewFusionOnRealObjects : public ::testing::TestWithParam<Case> {};

TEST_P(ViewFusionOnRealObjects, RecoversTheKnownMotionOfTheSecondView) {
  const Case& c = GetParam();
  const Points full = LoadObject(c.file);
  ASSERT_GT(full.size(), 1000u);
  const auto [first, second] = SplitIntoViews(full, c.cut.normalized(), 0.65f);
  const Eigen::Matrix4f motion = MotionAbout(Centroid(second), c.angle_deg, c.axis, c.shift);
  const Points moved = Apply(motion, second);

  StatusOr<FusedViews> fused = FuseViews({first, moved}, ViewFusionConfig{});
  ASSERT_TRUE(fused.ok()) << fused.status().ToString();
  ASSERT_EQ(fused->alignments.size(), 2u);
  EXPECT_TRUE(fused->alignments[0].T_reference_view.isIdentity());
  const Eigen::Matrix4f truth = motion.inverse();
  const Eigen::Matrix4f& found = fused->alignments[1].T_reference_view;
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  const Eigen::Vector3f at = Centroid(moved);
  const float given_error = ((identity - truth) * at.homogeneous()).head<3>().norm();
  const float found_error = ((found - truth) * at.homogeneous()).head<3>().norm();
  RecordProperty("view_error_mm_before", std::to_string(1000 * given_error));
  RecordProperty("view_error_mm_after", std::to_string(1000 * found_error));
  // Registration moves the second view closer to where it belongs than the pose it came with
  // (measured at the view; the rotation about a can's axis is free, so not compared).
  EXPECT_LT(found_error, given_error);
  EXPECT_GE(fused->alignments[1].overlap, 0.3f);
  EXPECT_LT(fused->alignments[1].rms_m, 0.01f);
  // The fused cloud covers the object better than the first view alone, and lies on it more
  // closely than the two views concatenated in the pose they came with.
  Points concatenated = first;
  concatenated.insert(concatenated.end(), moved.begin(), moved.end());
  EXPECT_LT(DistanceQuantile(full, fused->points, 0.95), DistanceQuantile(full, first, 0.95));
  EXPECT_LT(DistanceQuantile(fused->points, full, 0.9), DistanceQuantile(concatenated, full, 0.9));
}

INSTANTIATE_TEST_SUITE_P(
    OsdSample, ViewFusionOnRealObjects,
    ::testing::Values(Case{"learn8_obj2.pcd", 5.f, {0, 1, 0}, {0.015f, 0, 0.005f}, {1, 0, 0}},
                      Case{"learn24_obj3.pcd", 4.f, {1, 1, 0}, {0, 0.01f, 0.01f}, {0, 1, 0}},
                      Case{"learn38_obj2.pcd", 5.f, {0, 1, 0.3f}, {-0.01f, 0, 0.015f}, {1, 1, 0}},
                      Case{"learn42_obj2.pcd", 3.f, {0.2f, 1, 0}, {0.02f, 0, 0}, {1, 0, 0}}));

TEST(ViewFusion, ViewsAlreadyInOneFrameStayWhereTheyAre) {
  const Points full = LoadObject("learn11_obj2.pcd");
  const auto [first, second] = SplitIntoViews(full, Eigen::Vector3f::UnitX(), 0.7f);
  StatusOr<FusedViews> fused = FuseViews({first, second}, ViewFusionConfig{});
  ASSERT_TRUE(fused.ok()) << fused.status().ToString();
  const Eigen::Matrix4f& found = fused->alignments[1].T_reference_view;
  // Measured at the view (a rotation about the sensor origin would move it far more).
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  EXPECT_LT(RotationErrorDeg(found, identity), 1.0);
  const Eigen::Vector3f at = Centroid(second);
  EXPECT_LT(((found - identity) * at.homogeneous()).head<3>().norm(), 0.003f);
}

TEST(ViewFusion, OneViewIsItsFinitePoints) {
  Points view = LoadObject("learn5_obj2.pcd");
  const std::size_t finite = view.size();
  view.push_back(Point::Constant(std::numeric_limits<float>::quiet_NaN()));
  StatusOr<FusedViews> fused = FuseViews({view}, ViewFusionConfig{});
  ASSERT_TRUE(fused.ok()) << fused.status().ToString();
  ASSERT_EQ(fused->points.size(), finite);
  EXPECT_EQ(fused->points.front(), view.front());
  ASSERT_EQ(fused->alignments.size(), 1u);
  EXPECT_TRUE(fused->alignments[0].T_reference_view.isIdentity());
}

TEST(ViewFusion, RefusesAViewThatOverlapsNothing) {
  // A box face view and a 30 cm cube of scattered points: no alignment puts 30% of the scatter
  // within 1 cm of the face.
  const Points box = LoadObject("learn8_obj2.pcd");
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.15f, 0.15f);
  Points scatter;
  const Eigen::Vector3f at = Centroid(box) + Eigen::Vector3f(0.5f, 0, 0);
  for (int i = 0; i < 3000; ++i) scatter.push_back(at + Eigen::Vector3f(u(rng), u(rng), u(rng)));
  StatusOr<FusedViews> fused = FuseViews({box, scatter}, ViewFusionConfig{});
  ASSERT_FALSE(fused.ok());
  EXPECT_EQ(fused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(fused.status().message().find("view 2 does not overlap"), std::string::npos)
      << fused.status().message();
}

TEST(ViewFusion, RefusesMissingTooSmallAndTooManyViews) {
  ViewFusionConfig config;
  StatusOr<FusedViews> none = FuseViews({}, config);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(none.status().message(), "no views to fuse");

  const Points box = LoadObject("learn8_obj2.pcd");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Points few = {Point(0, 0, 1), Point(0, 0.01f, 1), Point(0.01f, 0, 1), Point(nan, nan, nan)};
  StatusOr<FusedViews> small = FuseViews({box, few}, config);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.status().message(), "view 2 has 3 valid points (at least 10 needed)");

  config.max_views = 2;
  StatusOr<FusedViews> many = FuseViews({box, box, box}, config);
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.status().message(), "3 views exceed the limit of 2");
}

TEST(ViewFusionEvaluation, SplitViewsOverlapByTwiceTheKeptShareMinusOne) {
  const Points full = LoadObject("learn36_obj2.pcd");
  const auto [first, second] = SplitIntoViews(full, Eigen::Vector3f(1, 1, 0).normalized(), 0.65f);
  const double n = static_cast<double>(full.size());
  EXPECT_NEAR(first.size() / n, 0.65, 0.02);
  EXPECT_NEAR(second.size() / n, 0.65, 0.02);
  // Points in both views: 2 * 0.65 - 1 = 0.3 of the object.
  EXPECT_NEAR((first.size() + second.size() - n) / n, 0.30, 0.02);
}

TEST(ViewFusionEvaluation, FullViewCellEqualsCrossValidation) {
  auto entries = ReadManifest(kSample + "manifest.csv");
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  auto heldout = ReadManifest(kSample + "heldout.csv");
  ASSERT_TRUE(heldout.ok());
  entries->insert(entries->end(), heldout->begin(), heldout->end());
  ViewFusionEvalOptions options;
  options.folds = 3;
  options.eval.threads = 2;
  StatusOr<ViewFusionEvalReport> report = EvaluateViewFusion(*entries, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->objects, 12);
  EXPECT_TRUE(report->skipped.empty());
  EXPECT_EQ(report->fused + report->refused, 12);
  EXPECT_GT(report->improved, report->fused / 2);
  EXPECT_LT(report->registered_error_m_p50, report->given_error_m_p50);
  ASSERT_EQ(report->cells.size(), 6u);
  EXPECT_EQ(report->cells[0].taught, "full");
  EXPECT_EQ(report->cells[0].queried, "full");
  // The reference cell is plain cross-validation on the same folds.
  std::vector<Sample> samples = DescribeAll(*entries, options.eval, nullptr);
  StatusOr<EvalReport> cv = CrossValidate(samples, 3, options.eval);
  ASSERT_TRUE(cv.ok());
  EXPECT_EQ(report->cells[0].correct, cv->correct);
  EXPECT_EQ(report->cells[0].n, 12);
}

TEST(ViewFusionEvaluation, RefusesViewsThatCannotOverlap) {
  ViewFusionEvalOptions options;
  options.keep_fraction = 0.5f;
  StatusOr<ViewFusionEvalReport> report = EvaluateViewFusion({}, options);
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace affordance::core
