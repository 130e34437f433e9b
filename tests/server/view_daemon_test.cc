// Classify and Teach with several views of one object, on the real affordanced over loopback:
// the daemon's answer for two uploaded views equals its answer for the cloud core::FuseViews
// makes of them, and every bad view gets a clear code naming it while the daemon keeps serving.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "config/manifest.h"
#include "core/eval/view_fusion_evaluation.h"
#include "core/fusion/view_fusion.h"
#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "daemon_process.h"

namespace affordance::testing {
namespace {

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  return context;
}

std::string Pcd(const core::Points& points) {
  core::Cloud cloud;
  cloud.points = points;
  cloud.width = static_cast<std::uint32_t>(points.size());
  return core::WritePcd(cloud);
}

struct TwoViews {
  core::Points first, second;  // the second a few degrees and a centimetre off
  std::string label;
};

TwoViews ViewsOfHeldOutObject() {
  auto entries = config::ReadManifestFile(SampleDir() + "/heldout.csv");
  EXPECT_TRUE(entries.ok());
  auto cloud = core::ReadCloudFile(entries->front().file);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  auto [first, second] = core::SplitIntoViews(core::FinitePoints(cloud->points, 100.f),
                                              Eigen::Vector3f::UnitX(), 0.65f);
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : second) centroid += p;
  centroid /= static_cast<float>(second.size());
  const Eigen::Affine3f motion = Eigen::Translation3f(centroid + Eigen::Vector3f(0.01f, 0, 0)) *
                                 Eigen::AngleAxisf(3.f * M_PI / 180.f, Eigen::Vector3f::UnitY()) *
                                 Eigen::Translation3f(-centroid);
  for (auto& p : second) p = motion * p;
  return {first, second, entries->front().labels.front()};
}

class ViewDaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<Daemon>(
        dir_.path(), "log_level: info\nseed_manifest: " + SampleDir() + "/manifest.csv\n");
    daemon_->Start();
    ASSERT_TRUE(daemon_->WaitServing()) << daemon_->log();
    stub_ = daemon_->Stub();
  }
  std::int64_t Instances() {
    v1::GetStatusResponse status;
    EXPECT_TRUE(stub_->GetStatus(Context().get(), {}, &status).ok());
    return status.instances();
  }
  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<v1::Affordance::Stub> stub_;
};

TEST_F(ViewDaemonTest, ClassifyWithViewsAnswersAsTheCoreFusedCloud) {
  const TwoViews views = ViewsOfHeldOutObject();
  v1::ClassifyRequest request;
  request.mutable_cloud()->set_file(Pcd(views.first));
  request.add_views()->set_file(Pcd(views.second));
  v1::ClassifyResponse fused_answer;
  ASSERT_TRUE(stub_->Classify(Context().get(), request, &fused_answer).ok());
  ASSERT_EQ(fused_answer.views_size(), 2);
  EXPECT_EQ(fused_answer.views(0).overlap(), 1.f);
  EXPECT_EQ(fused_answer.views(0).transform(0), 1.f);
  EXPECT_GE(fused_answer.views(1).overlap(), 0.3f);
  EXPECT_EQ(fused_answer.views(1).transform_size(), 16);
  EXPECT_EQ(fused_answer.input_points(), views.first.size() + views.second.size());
  ASSERT_GT(fused_answer.labels_size(), 0);
  EXPECT_EQ(fused_answer.labels(0).label(), views.label);

  // The reference: the same views fused by the core library, uploaded as one cloud.
  auto reference = core::FuseViews({views.first, views.second}, core::ViewFusionConfig{});
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  v1::ClassifyRequest single;
  single.mutable_cloud()->set_file(Pcd(reference->points));
  v1::ClassifyResponse single_answer;
  ASSERT_TRUE(stub_->Classify(Context().get(), single, &single_answer).ok());
  EXPECT_EQ(Answer(fused_answer), Answer(single_answer));
  EXPECT_EQ(fused_answer.preprocessed_points(), single_answer.preprocessed_points());
}

TEST_F(ViewDaemonTest, TeachWithViewsStoresOneFusedInstance) {
  const TwoViews views = ViewsOfHeldOutObject();
  const std::int64_t before = Instances();
  v1::TeachRequest request;
  request.mutable_cloud()->set_file(Pcd(views.first));
  request.add_views()->set_file(Pcd(views.second));
  request.add_labels(views.label);
  request.set_force_store(true);
  v1::TeachResponse response;
  ASSERT_TRUE(stub_->Teach(Context().get(), request, &response).ok());
  EXPECT_TRUE(response.stored());
  ASSERT_EQ(response.views_size(), 2);
  EXPECT_GE(response.views(1).overlap(), 0.3f);
  EXPECT_EQ(Instances(), before + 1);
}

TEST_F(ViewDaemonTest, BadViewsGetClearCodesAndTheDaemonKeepsServing) {
  const TwoViews views = ViewsOfHeldOutObject();
  const std::string first = Pcd(views.first);
  const std::int64_t before = Instances();
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.15f, 0.15f);
  core::Points scatter;
  for (int i = 0; i < 3000; ++i)
    scatter.push_back(views.first.front() + Eigen::Vector3f(0.5f + u(rng), u(rng), u(rng)));

  struct Case {
    const char* what;
    std::vector<std::string> extra;
    grpc::StatusCode code;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"malformed second view",
       {"VERSION 0.7\nWIDTH banana\n"},
       grpc::StatusCode::INVALID_ARGUMENT,
       "view 2: "},
      {"disjoint second view",
       {Pcd(scatter)},
       grpc::StatusCode::INVALID_ARGUMENT,
       "view 2 does not overlap"},
      {"too many views", std::vector<std::string>(8, first), grpc::StatusCode::INVALID_ARGUMENT,
       "9 views exceed fusion.max_views (8)"},
  };
  for (const Case& c : cases) {
    v1::ClassifyRequest classify;
    classify.mutable_cloud()->set_file(first);
    v1::TeachRequest teach;
    teach.mutable_cloud()->set_file(first);
    teach.add_labels("box");
    teach.set_force_store(true);
    for (const std::string& bytes : c.extra) {
      classify.add_views()->set_file(bytes);
      teach.add_views()->set_file(bytes);
    }
    v1::ClassifyResponse classified;
    const grpc::Status a = stub_->Classify(Context().get(), classify, &classified);
    EXPECT_EQ(a.error_code(), c.code) << c.what << ": " << a.error_message();
    EXPECT_EQ(a.error_message().rfind(c.message, 0), 0u) << c.what << ": " << a.error_message();
    v1::TeachResponse taught;
    const grpc::Status b = stub_->Teach(Context().get(), teach, &taught);
    EXPECT_EQ(b.error_code(), c.code) << c.what << ": " << b.error_message();
  }
  v1::ClassifyRequest kinect;
  kinect.set_source(v1::CLOUD_SOURCE_KINECT);
  kinect.add_views()->set_file(first);
  v1::ClassifyResponse response;
  const grpc::Status k = stub_->Classify(Context().get(), kinect, &response);
  EXPECT_EQ(k.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << k.error_message();
  EXPECT_EQ(daemon_->Health(), "SERVING");
  EXPECT_EQ(Instances(), before);
}

}  // namespace
}  // namespace affordance::testing
