// Open-set rejection and calibrated confidence (core/learning/calibration.h, platt.h,
// open_set.h) and their measures (core/eval/open_set_metrics.h). The knowledge bases are
// synthetic descriptor clouds whose classes (and foreignness) are known by construction; the
// references are a logistic model with known weights, a full refit, and brute-force counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "core/descriptor/shape_descriptor.h"
#include "core/eval/evaluation.h"
#include "core/eval/open_set_metrics.h"
#include "core/learning/calibration.h"
#include "core/learning/platt.h"

namespace affordance::core {
namespace {

// A representation whose only content is a descriptor near `centre` (similarity kDescriptor
// and the descriptor-only cascade read nothing else).
// The descriptor's length, as the descriptor itself makes it.
std::size_t DescriptorLength() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.f, 0.1f);
  Points points;
  for (int i = 0; i < 200; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return ComputeShapeDescriptor(points, DescriptorConfig{}).size();
}

Representation Near(const std::vector<float>& centre, float spread, std::mt19937& rng) {
  static const std::size_t length = DescriptorLength();
  std::normal_distribution<float> noise(0.f, spread / std::sqrt(float(length)));
  Representation rep;
  for (std::size_t i = 0; i < length; ++i)
    rep.descriptor.push_back((i < centre.size() ? centre[i] : 0.f) + noise(rng));
  return rep;
}

const std::vector<float> kBoxes = {0, 0, 0, 0}, kCylinders = {1, 0, 0, 0}, kForeign = {4, 4, 0, 0};

LearnerConfig DescriptorLearner(SimilarityKind kind) {
  LearnerConfig config;
  config.similarity = kind;
  config.rerank = SimilarityKind::kDescriptor;  // cascade: the descriptor shortlist alone
  config.shortlist = 4;
  config.similarity_config.descriptor_scale = 0.5f;
  return config;
}

Learner TwoClassBase(int per_class, unsigned seed, SimilarityKind kind) {
  std::mt19937 rng(seed);
  Learner learner(DescriptorLearner(kind));
  for (int i = 0; i < per_class; ++i) {
    EXPECT_TRUE(learner.Teach(Near(kBoxes, 0.1f, rng), {"box"}).ok());
    EXPECT_TRUE(learner.Teach(Near(kCylinders, 0.1f, rng), {"cylinder"}).ok());
  }
  return learner;
}

TEST(PlattTest, RecoversTheParametersOfAKnownLogisticModel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3), coin(0, 1);
  const PlattModel truth{0.5, 2.0};
  std::vector<PlattExample> examples;
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng);
    examples.push_back({x, coin(rng) < truth.Probability(x)});
  }
  const PlattModel fit = FitPlatt(examples);
  EXPECT_NEAR(fit.bias, 0.5, 0.1);
  EXPECT_NEAR(fit.slope, 2.0, 0.1);
}

TEST(PlattTest, SeparableAndEmptyExamplesGiveFiniteSensibleModels) {
  EXPECT_DOUBLE_EQ(FitPlatt({}).Probability(1), 0.5);
  std::vector<PlattExample> separable;
  for (int i = 0; i < 50; ++i) {
    separable.push_back({1 + 0.01 * i, true});
    separable.push_back({-1 - 0.01 * i, false});
  }
  const PlattModel fit = FitPlatt(separable);
  ASSERT_TRUE(std::isfinite(fit.bias) && std::isfinite(fit.slope));
  // Platt's smoothed targets keep it from certainty on the examples it saw.
  EXPECT_GT(fit.Probability(1), 0.9);
  EXPECT_LT(fit.Probability(-1), 0.1);
  EXPECT_LT(fit.Probability(1), 0.999);
  // All right: the smoothed base rate, whatever the score.
  std::vector<PlattExample> right(10, PlattExample{0.3, true});
  EXPECT_NEAR(FitPlatt(right).Probability(0.3), 11.0 / 12.0, 1e-6);
}

TEST(OpenSetConfigTest, ValidateNamesTheFieldOutOfRange) {
  EXPECT_TRUE(OpenSetConfig{}.Validate().ok());
  OpenSetConfig bad;
  bad.novelty_quantile = 1.5;
  EXPECT_NE(bad.Validate().message().find("novelty_quantile"), std::string::npos);
  bad = {};
  bad.novelty_neighbours = 0;
  EXPECT_NE(bad.Validate().message().find("novelty_neighbours"), std::string::npos);
  bad = {};
  bad.min_agreement = std::nan("");
  EXPECT_EQ(bad.Validate().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.novelty_gate_centre = 20;
  EXPECT_NE(bad.Validate().message().find("novelty_gate_centre"), std::string::npos);
  bad = {};
  bad.novelty_gate_slope = -1;
  EXPECT_NE(bad.Validate().message().find("novelty_gate_slope"), std::string::npos);
  bad = {};
  bad.surface_quantile = 1.5;
  EXPECT_NE(bad.Validate().message().find("surface_quantile"), std::string::npos);
}

TEST(OpenSetTest, TeachingTheReservedLabelIsAnError) {
  std::mt19937 rng(1);
  Learner learner(DescriptorLearner(SimilarityKind::kDescriptor));
  const auto status = learner.Teach(Near(kBoxes, 0.1f, rng), {"box", kUnknownLabel});
  EXPECT_EQ(status.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(learner.size(), 0u);
}

TEST(OpenSetTest, ForeignQueriesAnswerUnknownAndKnownOnesTheirLabelConfidently) {
  const Learner learner = TwoClassBase(20, 5, SimilarityKind::kDescriptor);
  Calibration calibration;
  calibration.Refit(learner);
  ASSERT_EQ(calibration.records().size(), 40u);
  std::mt19937 rng(99);
  int foreign_rejected = 0, known_right = 0;
  double known_confidence = 0, foreign_confidence = 0;
  for (int i = 0; i < 20; ++i) {
    const auto foreign = learner.Classify(Near(kForeign, 0.1f, rng));
    ASSERT_TRUE(foreign.ok());
    const OpenSetAnswer f = calibration.Judge(*foreign);
    foreign_rejected += f.rejected && f.label == kUnknownLabel;
    foreign_confidence += f.confidence / 20;
    const auto known = learner.Classify(Near(i % 2 ? kBoxes : kCylinders, 0.1f, rng));
    ASSERT_TRUE(known.ok());
    const OpenSetAnswer k = calibration.Judge(*known);
    EXPECT_TRUE(k.calibrated);
    known_right += !k.rejected && k.label == (i % 2 ? "box" : "cylinder");
    known_confidence += k.confidence / 20;
  }
  EXPECT_EQ(foreign_rejected, 20);
  EXPECT_GE(known_right, 19);  // the default keeps >= 95% of known objects answered
  EXPECT_GT(known_confidence, 0.8);
  EXPECT_LT(foreign_confidence, 0.2);
}

TEST(OpenSetTest, DisagreeingNeighboursAnswerUnknown) {
  const Learner learner = TwoClassBase(20, 6, SimilarityKind::kDescriptor);
  OpenSetConfig config;
  config.min_agreement = 0.9;
  config.novelty_factor = 0;  // disagreement alone
  Calibration calibration(config);
  calibration.Refit(learner);
  std::mt19937 rng(7);
  const auto between = learner.Classify(Near({0.5f, 0, 0, 0}, 0.01f, rng));
  ASSERT_TRUE(between.ok());
  ASSERT_LT(between->labels.front().score, 0.9);
  EXPECT_EQ(calibration.Judge(*between).label, kUnknownLabel);
}

// The surface test: a query the novelty test finds too far keeps its answer only when its
// surface blocks are as near the base as the base's own instances are to each other. The
// reference is the construction: an oddly sized box (extents and D2 blocks shifted, a box's
// surfaces), and a foreign object shifted in the same blocks and in its surfaces too.
TEST(OpenSetTest, TooFarButFamiliarSurfacesKeepTheAnswerUnfamiliarOnesDoNot) {
  std::vector<float> boxes(49, 0.f), cylinders(49, 0.f);
  for (int j = 19; j < 24; ++j) boxes[j] = 0.2f;      // flat faces
  for (int j = 24; j < 29; ++j) cylinders[j] = 0.2f;  // curved ones
  std::mt19937 rng(21);
  Learner learner(DescriptorLearner(SimilarityKind::kDescriptor));
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(learner.Teach(Near(boxes, 0.05f, rng), {"box"}).ok());
    ASSERT_TRUE(learner.Teach(Near(cylinders, 0.05f, rng), {"cylinder"}).ok());
  }
  OpenSetConfig on;
  on.surface_test = true;
  Calibration calibration(on);
  calibration.Refit(learner);
  ASSERT_GT(calibration.surface_threshold(), 0);
  std::vector<float> odd_box = boxes, foreign = boxes;
  for (int j = 0; j < 3; ++j) odd_box[j] = foreign[j] = 1.0f;     // three times the extents
  for (int j = 19; j < 29; ++j) foreign[j] = j % 2 ? 0.3f : 0.f;  // and other surfaces
  auto surface_of = [&](const Representation& r) {
    return [&learner, &r] { return learner.NearestSurface(r.descriptor).distance; };
  };
  const Representation odd_rep = Near(odd_box, 0.01f, rng), foreign_rep = Near(foreign, 0.01f, rng);
  const auto odd = learner.Classify(odd_rep), far = learner.Classify(foreign_rep);
  ASSERT_TRUE(odd.ok() && far.ok());
  const OpenSetAnswer odd_alone = calibration.Judge(*odd);
  ASSERT_TRUE(odd_alone.rejected) << "the novelty test alone finds the odd box too far";
  ASSERT_LT(odd_alone.novelty_ratio, 1);
  const OpenSetAnswer odd_answer = calibration.Judge(*odd, surface_of(odd_rep));
  EXPECT_FALSE(odd_answer.rejected);
  EXPECT_EQ(odd_answer.label, "box");
  EXPECT_GT(odd_answer.surface_ratio, 0);
  EXPECT_LE(odd_answer.surface_ratio, 1);
  EXPECT_GT(odd_answer.confidence, odd_alone.confidence) << "the gate places it by its surfaces";
  const OpenSetAnswer far_answer = calibration.Judge(*far, surface_of(foreign_rep));
  EXPECT_TRUE(far_answer.rejected);
  EXPECT_EQ(far_answer.label, kUnknownLabel);
  EXPECT_GT(far_answer.surface_ratio, 1);
  // Off (the default), the novelty test alone decides again.
  calibration.set_config(OpenSetConfig{});
  EXPECT_TRUE(calibration.Judge(*odd, surface_of(odd_rep)).rejected);
  // A known query near its class is answered without the surface test being asked.
  calibration.set_config(on);
  const auto known = learner.Classify(Near(boxes, 0.05f, rng));
  ASSERT_TRUE(known.ok());
  bool asked = false;
  const OpenSetAnswer known_answer =
      calibration.Judge(*known, [&asked] { return asked = true, 0.0; });
  EXPECT_FALSE(known_answer.rejected);
  EXPECT_FALSE(asked);
  EXPECT_EQ(known_answer.surface_ratio, 0);
}

// Incremental updates against the reference: a full refit of the same knowledge base.
void ExpectSameRecords(const Calibration& incremental, const Calibration& full) {
  ASSERT_EQ(incremental.records().size(), full.records().size());
  for (const auto& [id, want] : full.records()) {
    const CalibrationRecord& got = incremental.records().at(id);
    EXPECT_GT(want.held_out.nearest, 1e-3) << "degenerate base: similarities vanish";
    EXPECT_EQ(got.held_out.valid, want.held_out.valid) << id;
    EXPECT_DOUBLE_EQ(got.held_out.nearest, want.held_out.nearest) << id;
    EXPECT_DOUBLE_EQ(got.held_out.top_score, want.held_out.top_score) << id;
    EXPECT_EQ(got.held_out.correct, want.held_out.correct) << id;
    EXPECT_EQ(got.novel.valid, want.novel.valid) << id;
    EXPECT_DOUBLE_EQ(got.novel.nearest, want.novel.nearest) << id;
    EXPECT_DOUBLE_EQ(got.novel.top_score, want.novel.top_score) << id;
    EXPECT_DOUBLE_EQ(got.held_out.surface, want.held_out.surface) << id;
    EXPECT_EQ(got.held_out.surface_nearest, want.held_out.surface_nearest) << id;
  }
  EXPECT_DOUBLE_EQ(incremental.surface_threshold(), full.surface_threshold());
  EXPECT_DOUBLE_EQ(incremental.novelty_threshold(), full.novelty_threshold());
  EXPECT_DOUBLE_EQ(incremental.model().bias, full.model().bias);
  EXPECT_DOUBLE_EQ(incremental.model().slope, full.model().slope);
}

class IncrementalTest : public ::testing::TestWithParam<SimilarityKind> {};

TEST_P(IncrementalTest, TeachAndForgetUpdatesEqualAFullRefitAndProbeLess) {
  std::mt19937 rng(11);
  Learner learner(DescriptorLearner(GetParam()));
  OpenSetConfig both;
  both.novel_weight = 0.25;  // both probe kinds kept up to date
  Calibration incremental(both);
  for (int i = 0; i < 30; ++i) {
    const bool box = i % 3 != 0;
    auto plan =
        learner.Teach(Near(box ? kBoxes : kCylinders, 0.15f, rng), {box ? "box" : "cylinder"});
    ASSERT_TRUE(plan.ok());
    incremental.Update(learner, {learner.next_id() - 1}, {});
  }
  Calibration full(both);
  full.Refit(learner);
  ExpectSameRecords(incremental, full);
  // Full refits after every teach would have run 2 * (1 + ... + 30) = 930 probes.
  EXPECT_LT(incremental.probes_run(), 930);

  const std::vector<InstanceId> forgotten = {3, 7, 8};
  for (InstanceId id : forgotten) ASSERT_TRUE(learner.Remove(id));
  incremental.Update(learner, {}, forgotten);
  Calibration refit(both);
  refit.Refit(learner);
  ExpectSameRecords(incremental, refit);
}

INSTANTIATE_TEST_SUITE_P(Similarities, IncrementalTest,
                         ::testing::Values(SimilarityKind::kDescriptor, SimilarityKind::kCascade));

TEST(OpenSetTest, RestoreKeepsMatchingRecordsAndProbesOnlyTheMissing) {
  const Learner learner = TwoClassBase(10, 8, SimilarityKind::kDescriptor);
  OpenSetConfig both;
  both.novel_weight = 0.25;  // leave-label-out probes run too
  Calibration full(both);
  full.Refit(learner);
  std::vector<CalibrationRecord> saved;
  for (const auto& [id, r] : full.records())
    if (id != 4) saved.push_back(r);
  CalibrationRecord stale;
  stale.id = 999;  // an instance the learner no longer holds
  saved.push_back(stale);
  Calibration restored(both);
  restored.Restore(learner, saved);
  EXPECT_EQ(restored.probes_run(), 2);  // instance 4, held out and novel
  ExpectSameRecords(restored, full);
}

// The leave-label-out probes feed the confidence fit only: with novel_weight 0 (the default)
// only the held-out probes run, and the answers are those of a calibration that ran both.
TEST(OpenSetTest, WithoutNovelWeightOnlyTheHeldOutProbesRunAndAnswersAreTheSame) {
  const Learner learner = TwoClassBase(10, 8, SimilarityKind::kDescriptor);
  OpenSetConfig both;
  both.novel_weight = 1e-300;  // run, but weigh nothing
  Calibration lean, full(both);
  lean.Refit(learner);
  full.Refit(learner);
  EXPECT_EQ(lean.probes_run(), 20);
  EXPECT_EQ(full.probes_run(), 40);
  for (const auto& [id, r] : lean.records()) {
    EXPECT_FALSE(r.novel.valid) << id;
    EXPECT_TRUE(full.records().at(id).novel.valid) << id;
  }
  std::mt19937 rng(4);
  for (const auto& centre : {kBoxes, kCylinders, kForeign}) {
    auto c = learner.Classify(Near(centre, 0.1f, rng));
    ASSERT_TRUE(c.ok());
    EXPECT_NEAR(lean.Judge(*c).confidence, full.Judge(*c).confidence, 1e-9);
    EXPECT_EQ(lean.Judge(*c).rejected, full.Judge(*c).rejected);
  }
}

// The confidence's gate against its formula: the same base and Platt model without a gate
// (slope 0) give the ungated probability, and the ratio of the two is
// 1 / (1 + exp(-slope (u - centre))), u = log(novelty ratio) / log(median / threshold) of the
// base's held-out similarities (computed here from the records): near one for a query like the
// base's own, near zero for a foreign one.
TEST(OpenSetTest, TheGateScalesTheConfidenceInTheBasesOwnSpread) {
  const Learner learner = TwoClassBase(12, 5, SimilarityKind::kDescriptor);
  OpenSetConfig gated_config, plain_config;
  gated_config.novelty_gate_slope = 8;
  gated_config.novelty_gate_centre = 0.2;
  plain_config.novelty_gate_slope = 0;
  Calibration gated(gated_config), plain(plain_config);
  gated.Refit(learner);
  plain.Refit(learner);
  std::vector<double> held_out;
  for (const auto& [id, r] : gated.records()) held_out.push_back(r.held_out.nearest);
  std::sort(held_out.begin(), held_out.end());
  const double threshold = held_out[static_cast<std::size_t>(0.03 * (held_out.size() - 1))];
  ASSERT_DOUBLE_EQ(gated.novelty_threshold(), threshold);
  const double spread = std::log(held_out[held_out.size() / 2] / threshold);
  EXPECT_NEAR(gated.novelty_spread(), spread, 1e-12);
  std::mt19937 rng(6);
  std::vector<double> gates;
  for (const auto& centre : {kBoxes, kCylinders, kForeign}) {
    auto c = learner.Classify(Near(centre, 0.1f, rng));
    ASSERT_TRUE(c.ok());
    const OpenSetAnswer g = gated.Judge(*c), p = plain.Judge(*c);
    ASSERT_GT(p.confidence, 0.0);
    EXPECT_DOUBLE_EQ(g.novelty_ratio, p.novelty_ratio);
    const double gate = 1 / (1 + std::exp(-8 * (std::log(p.novelty_ratio) / spread - 0.2)));
    EXPECT_NEAR(g.confidence / p.confidence, gate, 1e-9);
    gates.push_back(gate);
  }
  EXPECT_GT(gates[0], 0.5) << "a box near the boxes";
  EXPECT_GT(gates[1], 0.5) << "a cylinder near the cylinders";
  EXPECT_LT(gates[2], 1e-3) << "a foreign query";
}

// Views of one object (a mesh's renders) are near-duplicates. Reference: a base holding one
// instance per object. With each object's copies in a group, the held-out probes see what the
// reference's do, so the novelty threshold is the reference's and fresh objects of the taught
// classes are answered; without groups every probe finds a copy of itself and rejects them.
TEST(OpenSetTest, GroupsOfNearDuplicateViewsKeepTheThresholdOfOneInstancePerObject) {
  constexpr int kObjects = 20, kCopies = 4;
  std::mt19937 rng(21);
  OpenSetConfig open_set;
  open_set.novelty_neighbours = 1;  // the nearest other object: identical in both bases
  Learner singles(DescriptorLearner(SimilarityKind::kDescriptor));
  Learner copies(DescriptorLearner(SimilarityKind::kDescriptor));
  Calibration grouped(open_set), ungrouped(open_set);
  for (int i = 0; i < kObjects; ++i) {
    const std::string label = i % 2 ? "box" : "cylinder";
    const Representation object = Near(i % 2 ? kBoxes : kCylinders, 0.1f, rng);
    ASSERT_TRUE(singles.Teach(object, {label}).ok());
    for (int c = 0; c < kCopies; ++c) {
      grouped.SetGroup(copies.next_id(), "mesh:" + std::to_string(i));
      ASSERT_TRUE(copies.Teach(object, {label}).ok());
    }
  }
  Calibration reference(open_set);
  reference.Refit(singles);
  grouped.Refit(copies);
  ungrouped.Refit(copies);
  EXPECT_EQ(grouped.GroupOf(1), "mesh:0");
  EXPECT_EQ(ungrouped.GroupOf(1), "");
  EXPECT_GT(reference.novelty_threshold(), 0.0);
  EXPECT_LT(reference.novelty_threshold(), 0.99);
  EXPECT_DOUBLE_EQ(grouped.novelty_threshold(), reference.novelty_threshold());
  EXPECT_GT(ungrouped.novelty_threshold(), 0.99) << "each probe finds a copy of itself";

  int answered_grouped = 0, answered_ungrouped = 0;
  constexpr int kFresh = 40;
  for (int i = 0; i < kFresh; ++i) {
    auto c = copies.Classify(Near(i % 2 ? kBoxes : kCylinders, 0.1f, rng));
    ASSERT_TRUE(c.ok());
    answered_grouped += !grouped.Judge(*c).rejected;
    answered_ungrouped += !ungrouped.Judge(*c).rejected;
  }
  EXPECT_GE(answered_grouped, kFresh * 8 / 10);
  EXPECT_EQ(answered_ungrouped, 0);
  auto foreign = copies.Classify(Near(kForeign, 0.1f, rng));
  ASSERT_TRUE(foreign.ok());
  EXPECT_TRUE(grouped.Judge(*foreign).rejected) << "groups do not open the door to foreign ones";
}

// Incremental updates of a grouped base (pairs of views) against a full refit with the same
// groups, and forgetting an instance forgets its group.
TEST(OpenSetTest, GroupedTeachAndForgetUpdatesEqualAFullRefit) {
  std::mt19937 rng(12);
  Learner learner(DescriptorLearner(SimilarityKind::kCascade));
  Calibration incremental;
  Representation view;
  for (int i = 0; i < 24; ++i) {
    const bool box = (i / 2) % 3 != 0;
    if (i % 2 == 0) view = Near(box ? kBoxes : kCylinders, 0.15f, rng);
    incremental.SetGroup(learner.next_id(), "object" + std::to_string(i / 2));
    ASSERT_TRUE(learner.Teach(Near(view.descriptor, 0.01f, rng), {box ? "box" : "cylinder"}).ok());
    incremental.Update(learner, {learner.next_id() - 1}, {});
  }
  Calibration full;
  for (InstanceId id = 1; id <= 24; ++id) full.SetGroup(id, incremental.GroupOf(id));
  full.Refit(learner);
  ExpectSameRecords(incremental, full);

  ASSERT_TRUE(learner.Remove(5));
  incremental.Update(learner, {}, {5});
  EXPECT_EQ(incremental.GroupOf(5), "");
  Calibration refit;
  for (InstanceId id = 1; id <= 24; ++id) refit.SetGroup(id, incremental.GroupOf(id));
  refit.Refit(learner);
  ExpectSameRecords(incremental, refit);
}

// Cross-validation folds by object: every view of a mesh in one fold, each fold one box and one
// cylinder mesh (stratified over the meshes); ungrouped samples fold as StratifiedFolds does.
TEST(GroupedFoldsTest, AMeshsViewsShareAFoldAndUngroupedSamplesFoldAsBefore) {
  std::vector<Sample> samples;
  for (int view = 0; view < 4; ++view)
    for (int mesh = 0; mesh < 6; ++mesh)
      samples.push_back({"m" + std::to_string(mesh) + "#view" + std::to_string(view),
                         {mesh % 2 ? "box" : "cylinder"},
                         {},
                         "m" + std::to_string(mesh)});
  const std::vector<int> fold_of = GroupedFolds(samples, 3, 1);
  std::map<std::string, std::set<int>> folds_of_mesh;
  std::map<int, std::multiset<std::string>> labels_in_fold;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    folds_of_mesh[samples[i].group].insert(fold_of[i]);
    if (i < 6) labels_in_fold[fold_of[i]].insert(samples[i].labels.front());
  }
  for (const auto& [mesh, folds] : folds_of_mesh) EXPECT_EQ(folds.size(), 1u) << mesh;
  ASSERT_EQ(labels_in_fold.size(), 3u);
  for (const auto& [fold, labels] : labels_in_fold)
    EXPECT_EQ(labels, (std::multiset<std::string>{"box", "cylinder"})) << fold;

  std::vector<Sample> scans;
  std::vector<std::vector<std::string>> label_sets;
  for (int i = 0; i < 10; ++i) {
    scans.push_back({"scan" + std::to_string(i), {i % 3 ? "box" : "cylinder"}, {}});
    label_sets.push_back(scans.back().labels);
  }
  EXPECT_EQ(GroupedFolds(scans, 3, 7), StratifiedFolds(label_sets, 3, 7));
}

TEST(OpenSetMetricsTest, AurocMatchesPairCountingAndEceAHandComputedCase) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<OpenSetOutcome> outcomes;
  for (int i = 0; i < 200; ++i) {
    OpenSetOutcome o;
    o.foreign = i % 3 == 0;
    o.confidence = std::round(10 * (o.foreign ? u(rng) * 0.7 : 0.3 + 0.7 * u(rng))) / 10;
    o.nearest_right = !o.foreign;
    outcomes.push_back(o);
  }
  double pairs = 0, total = 0;
  for (const auto& k : outcomes)
    for (const auto& f : outcomes)
      if (!k.foreign && f.foreign) {
        total += 1;
        pairs += k.confidence > f.confidence ? 1 : k.confidence == f.confidence ? 0.5 : 0;
      }
  EXPECT_NEAR(ComputeOpenSetMetrics(outcomes).auroc, pairs / total, 1e-12);

  // Ten answers at 0.95, nine right: the one bin is off by |0.9 - 0.95|.
  std::vector<OpenSetOutcome> ten(10);
  for (int i = 0; i < 10; ++i) ten[i] = {0.95, false, false, i != 0, 0, 0, ""};
  EXPECT_NEAR(ComputeOpenSetMetrics(ten).ece, 0.05, 1e-12);
  const auto curve = RiskCoverage(ten);
  ASSERT_EQ(curve.size(), 1u);  // one confidence: one point
  EXPECT_DOUBLE_EQ(curve.back().coverage, 1.0);
  EXPECT_DOUBLE_EQ(curve.back().risk, 0.1);
}

TEST(OpenSetMetricsTest, RejectionCountsSplitKnownAndForeign) {
  std::vector<OpenSetOutcome> outcomes = {
      {0.9, false, false, true, 0, 0, ""},  // known, answered right
      {0.8, false, true, true, 0, 0, ""},   // known, rejected: not counted as answered right
      {0.2, true, true, false, 0, 0, ""},   // foreign, rejected
      {0.6, true, false, false, 0, 0, ""},  // foreign, answered a label
  };
  const OpenSetMetrics m = ComputeOpenSetMetrics(outcomes);
  EXPECT_EQ(m.known, 2);
  EXPECT_EQ(m.foreign, 2);
  EXPECT_DOUBLE_EQ(m.accuracy_known, 0.5);
  EXPECT_DOUBLE_EQ(m.rejected_known, 0.5);
  EXPECT_DOUBLE_EQ(m.rejected_foreign, 0.5);
  EXPECT_DOUBLE_EQ(m.auroc, 1.0);
}

}  // namespace
}  // namespace affordance::core
