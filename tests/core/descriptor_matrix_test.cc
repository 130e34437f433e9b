// The contiguous descriptor matrix against DescriptorDistance (the reference, bit for bit), and
// the learner's shortlist over it against a brute-force ranking of Similarity(kDescriptor).
#include "core/descriptor/descriptor_matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/descriptor/shape_descriptor.h"
#include "core/learning/learner.h"

namespace affordance::core {
namespace {

constexpr std::size_t kLength = 49;

// Components in [-spread, spread]. Above ~0.1 most distances are so large that the similarity
// reaches its floor of 1e-9 and ties.
std::vector<float> RandomDescriptor(std::mt19937& rng, float spread = 2.f) {
  std::uniform_real_distribution<float> u(-spread, spread);
  std::vector<float> d(kLength);
  for (float& v : d) v = u(rng);
  return d;
}

std::vector<float> AllDistances(const DescriptorMatrix& m, const std::vector<float>& query) {
  std::vector<float> out(m.size(), -1.f);
  m.Distances(query, 0, m.blocks(), out.data());
  return out;
}

TEST(DescriptorMatrix, DistancesEqualDescriptorDistanceBitForBit) {
  std::mt19937 rng(3);
  std::vector<std::vector<float>> rows;
  DescriptorMatrix m;
  for (int i = 0; i < 203; ++i) {  // not a multiple of the block width
    rows.push_back(RandomDescriptor(rng));
    m.Append(rows.back());
  }
  ASSERT_EQ(m.size(), rows.size());
  for (int q = 0; q < 5; ++q) {
    const std::vector<float> query = RandomDescriptor(rng);
    const std::vector<float> got = AllDistances(m, query);
    for (std::size_t i = 0; i < rows.size(); ++i)
      ASSERT_EQ(got[i], DescriptorDistance(query, rows[i])) << "row " << i;
  }
}

TEST(DescriptorMatrix, SurfaceDistancesEqualSurfaceDescriptorDistanceBitForBit) {
  std::mt19937 rng(6);
  std::vector<std::vector<float>> rows;
  DescriptorMatrix m;
  for (int i = 0; i < 21; ++i) {
    rows.push_back(RandomDescriptor(rng));
    m.Append(rows.back());
  }
  m.Append({});  // no descriptor: infinitely far
  const std::vector<float> query = RandomDescriptor(rng);
  std::vector<float> got(m.size(), -1.f);
  m.SurfaceDistances(query, got.data());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(got[i], SurfaceDescriptorDistance(query, rows[i])) << "row " << i;
    EXPECT_LE(got[i], DescriptorDistance(query, rows[i])) << "a part of the whole distance";
  }
  EXPECT_TRUE(std::isinf(got.back()));
  // Only the surface blocks count: changing the extents and D2 blocks changes nothing.
  std::vector<float> resized = rows[0];
  for (int j = 0; j < 19; ++j) resized[j] += 1.f;
  EXPECT_EQ(SurfaceDescriptorDistance(query, resized), SurfaceDescriptorDistance(query, rows[0]));
  EXPECT_EQ(SurfaceDescriptorDistance(rows[0], rows[0]), 0.f);
}

TEST(LearnerNearestSurface, IsTheBruteForceMinimumOverTheInstancesKept) {
  std::mt19937 rng(8);
  Learner learner(LearnerConfig{});
  std::vector<std::vector<float>> rows;
  for (int i = 0; i < 30; ++i) {
    rows.push_back(RandomDescriptor(rng, 0.2f));
    Instance instance;
    instance.id = i + 1;
    instance.labels = {i % 2 ? "a" : "b"};
    instance.representation.descriptor = rows.back();
    learner.Add(std::move(instance));
  }
  const std::vector<float> query = RandomDescriptor(rng, 0.2f);
  auto brute = [&](bool odd_only) {
    Learner::SurfaceMatch best;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double d = SurfaceDescriptorDistance(query, rows[i]);
      if ((!odd_only || i % 2 == 1) && d < best.distance) best = {d, InstanceId(i + 1)};
    }
    return best;
  };
  const Learner::SurfaceMatch all = learner.NearestSurface(query);
  EXPECT_EQ(all.id, brute(false).id);
  EXPECT_EQ(all.distance, brute(false).distance);
  const Learner::SurfaceMatch kept =
      learner.NearestSurface(query, [](const Instance& i) { return i.labels[0] == "b"; });
  EXPECT_EQ(kept.id, brute(true).id);
  EXPECT_EQ(kept.distance, brute(true).distance);
  const Learner::SurfaceMatch none =
      learner.NearestSurface(query, [](const Instance&) { return true; });
  EXPECT_EQ(none.id, 0u);
  EXPECT_TRUE(std::isinf(none.distance));
}

TEST(DescriptorMatrix, BlockRangesWriteOnlyTheirRows) {
  std::mt19937 rng(4);
  DescriptorMatrix m;
  for (int i = 0; i < 40; ++i) m.Append(RandomDescriptor(rng));
  const std::vector<float> query = RandomDescriptor(rng);
  std::vector<float> out(m.size(), -1.f);
  m.Distances(query, 1, 3, out.data());  // rows 8 .. 23
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out[i] >= 0.f, i >= 8 && i < 24) << "row " << i;
}

TEST(DescriptorMatrix, WrongLengthsAreInfinitelyFar) {
  std::mt19937 rng(5);
  DescriptorMatrix m;
  m.Append(RandomDescriptor(rng));
  m.Append({});                           // an object Describe gave no descriptor
  m.Append(std::vector<float>(12, 0.f));  // another layout
  const std::vector<float> got = AllDistances(m, RandomDescriptor(rng));
  EXPECT_TRUE(std::isfinite(got[0]));
  EXPECT_TRUE(std::isinf(got[1]));
  EXPECT_TRUE(std::isinf(got[2]));
  for (float d : AllDistances(m, {})) EXPECT_TRUE(std::isinf(d));  // a query without one
}

TEST(DescriptorMatrix, EraseMovesTheLaterRowsUp) {
  std::mt19937 rng(6);
  std::vector<std::vector<float>> rows;
  DescriptorMatrix m;
  for (int i = 0; i < 17; ++i) {
    rows.push_back(RandomDescriptor(rng));
    m.Append(rows.back());
  }
  for (std::size_t at : {16u, 0u, 7u, 8u}) {  // last, first, across a block boundary
    m.Erase(at);
    rows.erase(rows.begin() + at);
  }
  const std::vector<float> query = RandomDescriptor(rng);
  const std::vector<float> got = AllDistances(m, query);
  ASSERT_EQ(got.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    EXPECT_EQ(got[i], DescriptorDistance(query, rows[i])) << "row " << i;
  while (m.size() > 0) m.Erase(0);
  EXPECT_EQ(m.blocks(), 0u);
}

// The cascade with the descriptor as its rerank returns the shortlist itself: it must be the
// `shortlist` most similar instances by Similarity(kDescriptor), after removals and
// replacements too.
TEST(LearnerShortlist, EqualsTheBruteForceRankingOfTheDescriptorSimilarity) {
  std::mt19937 rng(7);
  LearnerConfig config;
  config.similarity = SimilarityKind::kCascade;
  config.rerank = SimilarityKind::kDescriptor;
  config.shortlist = 16;
  Learner learner(config);
  for (int i = 1; i <= 300; ++i) {
    Instance inst;
    inst.id = i;
    inst.labels = {i % 2 ? "a" : "b"};
    inst.representation.descriptor = RandomDescriptor(rng, 0.05f);
    learner.Add(std::move(inst));
  }
  for (InstanceId id : {5, 77, 300}) ASSERT_TRUE(learner.Remove(id));
  Instance replaced;
  replaced.id = 10;
  replaced.labels = {"a"};
  replaced.representation.descriptor = RandomDescriptor(rng, 0.05f);
  learner.Add(std::move(replaced));

  for (int q = 0; q < 10; ++q) {
    Representation query;
    query.descriptor = RandomDescriptor(rng, 0.05f);
    std::vector<std::pair<double, InstanceId>> reference;
    for (const auto& inst : learner.instances())
      reference.push_back(
          {Similarity(SimilarityKind::kDescriptor, query, inst->representation, {}), inst->id});
    std::sort(reference.begin(), reference.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    const auto probe = learner.ProbeExcluding(query, {});
    ASSERT_TRUE(probe.ok());
    ASSERT_EQ(probe->depends.size(), 16u);
    ASSERT_GT(reference[15].first, reference.back().first);  // no tie at the floor
    for (std::size_t i = 0; i < 16; ++i) EXPECT_EQ(probe->depends[i], reference[i].second);
    EXPECT_EQ(probe->admit_similarity, reference[15].first);
    const auto c = learner.Classify(query);
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->nearest.front().id, reference.front().second);
    EXPECT_EQ(c->nearest.front().similarity, reference.front().first);
  }
}

TEST(LearnerShortlist, ExcludedInstancesNeverEnterAndCancellationIsReported) {
  std::mt19937 rng(8);
  LearnerConfig config;
  config.rerank = SimilarityKind::kDescriptor;
  Learner learner(config);
  for (int i = 1; i <= 40; ++i) {
    Instance inst;
    inst.id = i;
    inst.labels = {"a"};
    inst.representation.descriptor = RandomDescriptor(rng, 0.05f);
    learner.Add(std::move(inst));
  }
  Representation query;
  query.descriptor = RandomDescriptor(rng, 0.05f);
  const auto odd_only =
      learner.ProbeExcluding(query, [](const Instance& inst) { return inst.id % 2 == 0; });
  ASSERT_TRUE(odd_only.ok());
  EXPECT_EQ(odd_only->depends.size(), 16u);
  for (InstanceId id : odd_only->depends) EXPECT_EQ(id % 2, 1);
  // Fewer candidates than the shortlist: every one is kept and nothing is cut off.
  const auto few = learner.ProbeExcluding(query, [](const Instance& inst) { return inst.id > 3; });
  ASSERT_TRUE(few.ok());
  EXPECT_EQ(few->depends.size(), 3u);
  EXPECT_EQ(few->admit_similarity, 0.0);
  const auto cancelled = learner.Classify(query, [] { return true; });
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.status().code(), StatusCode::kCancelled);
}

}  // namespace
}  // namespace affordance::core
