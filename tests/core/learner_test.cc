// IB1/IB2/IB3/k-NN behaviour on synthetic shapes whose class is known by construction.
#include "core/learning/learner.h"

#include <gtest/gtest.h>

#include <random>

#include "core/descriptor/shape_descriptor.h"

namespace affordance::core {
namespace {

// A box surface of the given size, sampled uniformly on its six faces.
Points BoxSurface(const Eigen::Vector3f& size, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const float areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const float total = areas[0] + areas[1] + areas[2];
  Points points;
  for (int i = 0; i < n; ++i) {
    const float pick = u(rng) * total;
    const int axis = pick < areas[0] ? 0 : pick < areas[0] + areas[1] ? 1 : 2;
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    p[axis] = u(rng) < 0.5f ? 0.f : 1.f;
    points.push_back(p.cwiseProduct(size) + Eigen::Vector3f(0, 0, 1));
  }
  return points;
}

Representation Describe(const Points& points) {
  Representation rep;
  rep.cloud = points;
  rep.descriptor = ComputeShapeDescriptor(points, DescriptorConfig{});
  rep.BuildIndex();
  return rep;
}

struct Example {
  Representation rep;
  std::vector<std::string> labels;
  bool noisy = false;
};

// Label "long" when the box is more than 2.5x longer than wide; `noise` of the labels flipped.
std::vector<Example> Problem(int n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Example> out;
  for (int i = 0; i < n; ++i) {
    const bool is_long = i % 2 == 0;
    const float width = 0.08f + 0.04f * u(rng);
    const float length = width * (is_long ? 3.5f + 2.f * u(rng) : 1.0f + 0.6f * u(rng));
    Example e;
    e.rep = Describe(
        BoxSurface(Eigen::Vector3f(length, width, width * (0.8f + 0.4f * u(rng))), 600, rng));
    e.noisy = u(rng) < noise;
    e.labels = {(is_long != e.noisy) ? "long" : "short"};
    out.push_back(std::move(e));
  }
  return out;
}

LearnerConfig ConfigFor(LearnerKind kind, int k = 1) {
  LearnerConfig c;
  c.learner = kind;
  c.similarity = SimilarityKind::kDescriptor;
  c.k = k;
  return c;
}

double Accuracy(const Learner& learner, const std::vector<Example>& test) {
  int correct = 0;
  for (const Example& e : test) {
    auto c = learner.Classify(e.rep);
    EXPECT_TRUE(c.ok());
    const bool is_long = !e.noisy ? e.labels[0] == "long" : e.labels[0] != "long";
    if (c.ok() && PredictedLabels(*c)[0] == (is_long ? "long" : "short")) ++correct;
  }
  return double(correct) / test.size();
}

class LearnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    train_ = new std::vector<Example>(Problem(240, 0.15, 11));
    test_ = new std::vector<Example>(Problem(80, 0.0, 12));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
  }
  static Learner Train(LearnerConfig config) {
    Learner learner(config);
    for (const Example& e : *train_) EXPECT_TRUE(learner.Teach(e.rep, e.labels).ok());
    return learner;
  }
  static std::vector<Example>* train_;
  static std::vector<Example>* test_;
};
std::vector<Example>* LearnerTest::train_ = nullptr;
std::vector<Example>* LearnerTest::test_ = nullptr;

TEST_F(LearnerTest, Ib1StoresEverythingAndLearnsTheConcept) {
  const Learner ib1 = Train(ConfigFor(LearnerKind::kIb1));
  EXPECT_EQ(ib1.size(), train_->size());
  EXPECT_GT(Accuracy(ib1, *test_), 0.7);
}

TEST_F(LearnerTest, Ib2StoresOnlyMisclassifiedInstances) {
  const Learner ib2 = Train(ConfigFor(LearnerKind::kIb2));
  EXPECT_LT(ib2.size(), train_->size() / 2);
  EXPECT_GT(ib2.size(), 1u);
}

TEST_F(LearnerTest, Ib3StoresFewerThanIb2AtNoWorseAccuracy) {
  const Learner ib2 = Train(ConfigFor(LearnerKind::kIb2));
  const Learner ib3 = Train(ConfigFor(LearnerKind::kIb3));
  const double acc2 = Accuracy(ib2, *test_), acc3 = Accuracy(ib3, *test_);
  EXPECT_LT(ib3.size(), ib2.size());
  EXPECT_GE(acc3, acc2 - 1e-9) << "IB2 " << acc2 << " (" << ib2.size() << " stored), IB3 " << acc3
                               << " (" << ib3.size() << " stored)";
}

TEST_F(LearnerTest, DistanceWeightedKnnBeatsNoiseBetterThanIb1) {
  const Learner ib1 = Train(ConfigFor(LearnerKind::kIb1));
  const Learner knn = Train(ConfigFor(LearnerKind::kKnn, 7));
  EXPECT_GE(Accuracy(knn, *test_), Accuracy(ib1, *test_));
  EXPECT_GT(Accuracy(knn, *test_), 0.85);
}

TEST(Learner, MultiLabelInstancesVoteForEveryLabel) {
  std::mt19937 rng(5);
  Learner learner(ConfigFor(LearnerKind::kKnn, 1));
  const Points door = BoxSurface(Eigen::Vector3f(0.9f, 0.05f, 2.0f), 800, rng);
  const Points cube = BoxSurface(Eigen::Vector3f(0.3f, 0.3f, 0.3f), 800, rng);
  ASSERT_TRUE(learner.Teach(Describe(door), {"grab_push", "rigid"}).ok());
  ASSERT_TRUE(learner.Teach(Describe(cube), {"rigid"}).ok());
  const auto c =
      learner.Classify(Describe(BoxSurface(Eigen::Vector3f(0.85f, 0.05f, 1.9f), 800, rng)));
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(PredictedLabels(*c), (std::vector<std::string>{"grab_push", "rigid"}));
  ASSERT_EQ(c->nearest.size(), 2u);
  EXPECT_EQ(c->nearest[0].labels, (std::vector<std::string>{"grab_push", "rigid"}));
  EXPECT_GT(c->nearest[0].similarity, c->nearest[1].similarity);
}

TEST(Learner, RefusesMissingLabelsAndEmptyKnowledgeBase) {
  std::mt19937 rng(6);
  Learner learner(ConfigFor(LearnerKind::kIb2));
  const Representation rep = Describe(BoxSurface(Eigen::Vector3f(0.2f, 0.2f, 0.2f), 300, rng));
  EXPECT_EQ(learner.Classify(rep).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(learner.Teach(rep, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(learner.Teach(rep, {""}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(learner.size(), 0u);
}

TEST(Learner, Ib2SkipsCorrectlyClassifiedUnlessForced) {
  std::mt19937 rng(7);
  Learner learner(ConfigFor(LearnerKind::kIb2));
  const auto a = Describe(BoxSurface(Eigen::Vector3f(0.2f, 0.2f, 0.2f), 400, rng));
  const auto b = Describe(BoxSurface(Eigen::Vector3f(0.21f, 0.2f, 0.2f), 400, rng));
  ASSERT_TRUE(learner.Teach(a, {"rigid"}).ok());
  auto plan = learner.Teach(b, {"rigid"});
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->correct);
  EXPECT_FALSE(plan->store);
  EXPECT_EQ(learner.size(), 1u);
  plan = learner.Teach(b, {"rigid"}, /*force_store=*/true);
  EXPECT_TRUE(plan->store);
  EXPECT_EQ(learner.size(), 2u);
  EXPECT_TRUE(learner.Remove(learner.instances().back()->id));
  EXPECT_FALSE(learner.Remove(12345));
  EXPECT_EQ(learner.size(), 1u);
}

TEST(Learner, ClassifyHonoursCancellation) {
  std::mt19937 rng(8);
  Learner learner(ConfigFor(LearnerKind::kKnn, 3));
  for (int i = 0; i < 20; ++i)
    learner.Add(Instance{
        i + 1, {"rigid"}, Describe(BoxSurface(Eigen::Vector3f(0.2f, 0.2f, 0.2f), 200, rng)), {}});
  const auto rep = Describe(BoxSurface(Eigen::Vector3f(0.2f, 0.2f, 0.2f), 200, rng));
  const auto c = learner.Classify(rep, [] { return true; });
  EXPECT_EQ(c.status().code(), StatusCode::kCancelled);
}

}  // namespace
}  // namespace affordance::core

namespace affordance::core {
namespace {

// What a store commits beside a Teach is the state the learner reaches by applying it.
TEST_F(LearnerTest, StateAfterTeachIsTheStateApplyLeaves) {
  Learner learner(ConfigFor(LearnerKind::kIb3));
  for (std::size_t i = 0; i < train_->size(); ++i) {
    const Example& e = (*train_)[i];
    std::vector<std::string> labels = e.labels;
    if (i % 3 == 0) labels.insert(labels.begin(), "zz_extra");  // unsorted multi-label sets too
    const Learner::TeachState predicted = learner.StateAfterTeach(labels);
    auto plan = learner.PlanTeach(e.rep, labels, false);
    ASSERT_TRUE(plan.ok());
    Instance instance;
    instance.id = learner.next_id();
    instance.labels = labels;
    instance.representation = e.rep;
    learner.Apply(*plan, std::move(instance));
    ASSERT_EQ(learner.taught(), predicted.taught);
    ASSERT_EQ(learner.class_counts(), predicted.class_counts) << "after example " << i;
  }
}

}  // namespace
}  // namespace affordance::core
