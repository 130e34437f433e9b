// Lazy kd-trees (Learner::Add's default, IndexBuild::kLazy) against the reference, eager building
// (every tree built at Add, the former behaviour): on the real mOSD sample objects of
// tests/data/osd_sample, every similarity and learner must give the same labels, scores,
// neighbours and similarities, bit for bit; and concurrent classifications that race to build
// the same trees must too.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"

namespace affordance::core {
namespace {

struct Sample {
  Representation rep;  // described, tree built (a query)
  std::string label;
};

// The described objects of manifest.csv and heldout.csv (file,label rows).
const std::vector<Sample>& Samples() {
  static const std::vector<Sample> samples = [] {
    std::vector<Sample> out;
    const std::string dir = std::string(TEST_DATA_DIR) + "/osd_sample/";
    for (const char* list : {"manifest.csv", "heldout.csv"}) {
      std::ifstream in(dir + list);
      std::string line;
      std::getline(in, line);  // header
      while (std::getline(in, line)) {
        const auto comma = line.find(',');
        if (comma == std::string::npos) continue;
        auto cloud = ReadCloudFile(dir + line.substr(0, comma));
        EXPECT_TRUE(cloud.ok()) << line;
        if (!cloud.ok()) continue;
        auto rep = Describe(*cloud, PipelineConfig{});
        EXPECT_TRUE(rep.ok()) << line << ": " << rep.status().message();
        if (rep.ok()) out.push_back({std::move(rep).value(), line.substr(comma + 1)});
      }
    }
    return out;
  }();
  return samples;
}

// Every sample but `held_out`, with ids 1.., trees dropped (as loaded from the store).
void Fill(Learner* learner, std::size_t held_out, Learner::IndexBuild build) {
  const auto& samples = Samples();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i == held_out) continue;
    Instance instance;
    instance.id = static_cast<InstanceId>(i + 1);
    instance.labels = {samples[i].label};
    instance.representation = samples[i].rep;
    instance.representation.tree.reset();
    learner->Add(std::move(instance), build);
  }
}

void ExpectSame(const Classification& lazy, const Classification& eager, const std::string& what) {
  ASSERT_EQ(lazy.labels.size(), eager.labels.size()) << what;
  for (std::size_t i = 0; i < lazy.labels.size(); ++i) {
    EXPECT_EQ(lazy.labels[i].label, eager.labels[i].label) << what;
    EXPECT_EQ(lazy.labels[i].score, eager.labels[i].score) << what;  // exact: same arithmetic
  }
  ASSERT_EQ(lazy.nearest.size(), eager.nearest.size()) << what;
  for (std::size_t i = 0; i < lazy.nearest.size(); ++i) {
    EXPECT_EQ(lazy.nearest[i].id, eager.nearest[i].id) << what;
    EXPECT_EQ(lazy.nearest[i].labels, eager.nearest[i].labels) << what;
    EXPECT_EQ(lazy.nearest[i].similarity, eager.nearest[i].similarity) << what;
  }
}

struct Variant {
  std::string name;
  LearnerConfig config;
};

std::vector<Variant> Variants() {
  std::vector<Variant> out;
  for (SimilarityKind kind :
       {SimilarityKind::kIcp, SimilarityKind::kPrimGeomCount, SimilarityKind::kPrimGeomTypes,
        SimilarityKind::kPrimGeomHeuristic, SimilarityKind::kDescriptor}) {
    for (LearnerKind learner : {LearnerKind::kKnn, LearnerKind::kIb1}) {
      LearnerConfig c;
      c.similarity = kind;
      c.learner = learner;
      c.k = learner == LearnerKind::kIb1 ? 1 : 3;
      out.push_back({std::string(SimilarityKindName(kind)) + "/" + LearnerKindName(learner), c});
    }
  }
  for (SimilarityKind rerank : {SimilarityKind::kIcp, SimilarityKind::kPrimGeomHeuristic}) {
    LearnerConfig c;  // the default cascade, shortlist smaller than the knowledge base
    c.similarity = SimilarityKind::kCascade;
    c.rerank = rerank;
    c.shortlist = 4;
    out.push_back({std::string("cascade+") + SimilarityKindName(rerank), c});
  }
  return out;
}

TEST(LearnerLazyIndex, SameClassificationsAsEagerOnOsdObjects) {
  const auto& samples = Samples();
  ASSERT_GE(samples.size(), 12u);
  int icp_aligned = 0;
  for (std::size_t q = 0; q < samples.size(); ++q) {
    Learner eager{LearnerConfig{}}, lazy{LearnerConfig{}};
    Fill(&eager, q, Learner::IndexBuild::kEager);
    Fill(&lazy, q, Learner::IndexBuild::kLazy);
    ASSERT_EQ(eager.IndexedCount(), eager.size());
    ASSERT_EQ(lazy.IndexedCount(), 0u);
    for (const Variant& v : Variants()) {
      const auto e = eager.Classify(samples[q].rep, {}, &v.config);
      const auto l = lazy.Classify(samples[q].rep, {}, &v.config);
      ASSERT_TRUE(e.ok() && l.ok()) << v.name;
      ExpectSame(*l, *e, v.name + " query " + std::to_string(q));
      if (v.config.similarity == SimilarityKind::kIcp)  // 1e-9 is the answer without a tree
        for (const Neighbour& n : e->nearest) icp_aligned += n.similarity > 1e-6;
    }
    // Only ICP (exhaustive here) reads the trees: all built now, by the learner, once.
    EXPECT_EQ(lazy.IndexedCount(), lazy.size());
  }
  EXPECT_GT(icp_aligned, 0) << "ICP never aligned: the comparison would be vacuous";
}

TEST(LearnerLazyIndex, BuildsOnlyTheTreesTheSimilarityReads) {
  const auto& samples = Samples();
  ASSERT_GE(samples.size(), 12u);
  Learner lazy{LearnerConfig{}};
  Fill(&lazy, 0, Learner::IndexBuild::kLazy);
  LearnerConfig c;  // default cascade: descriptor shortlist, PrimGeom rerank: no tree read
  c.shortlist = 4;
  ASSERT_TRUE(lazy.Classify(samples[0].rep, {}, &c).ok());
  EXPECT_EQ(lazy.IndexedCount(), 0u);
  c.rerank = SimilarityKind::kIcp;  // the shortlist's trees only
  ASSERT_TRUE(lazy.Classify(samples[0].rep, {}, &c).ok());
  EXPECT_EQ(lazy.IndexedCount(), 4u);
  // IndexedInstance builds on demand and returns the same tree afterwards.
  const KdTree* tree = lazy.IndexedInstance(5).representation.tree.get();
  ASSERT_NE(tree, nullptr);
  EXPECT_EQ(tree->size(), lazy.instances()[5]->representation.cloud.size());
  EXPECT_EQ(lazy.IndexedInstance(5).representation.tree.get(), tree);
  // Removing instances keeps the once-flags parallel to the instances.
  const std::size_t indexed = lazy.IndexedCount();
  const bool had_tree = lazy.instances()[0]->representation.tree != nullptr;
  ASSERT_TRUE(lazy.Remove(lazy.instances()[0]->id));
  EXPECT_EQ(lazy.IndexedCount(), indexed - (had_tree ? 1 : 0));
  for (std::size_t i = 0; i < lazy.size(); ++i)
    EXPECT_NE(lazy.IndexedInstance(i).representation.tree, nullptr);
  EXPECT_EQ(lazy.IndexedCount(), lazy.size());
}

TEST(LearnerLazyIndex, ConcurrentClassificationsBuildEachTreeOnce) {
  const auto& samples = Samples();
  ASSERT_GE(samples.size(), 12u);
  LearnerConfig config;
  config.similarity = SimilarityKind::kIcp;  // every instance's tree, from every thread
  config.threads = 2;                        // and in parallel inside each classification
  Learner eager{config};
  Fill(&eager, 0, Learner::IndexBuild::kEager);
  std::vector<Classification> reference;
  for (const Sample& s : samples) {
    auto c = eager.Classify(s.rep);
    ASSERT_TRUE(c.ok());
    reference.push_back(*c);
  }
  for (int round = 0; round < 2; ++round) {  // a fresh lazy learner each round: new races
    Learner lazy{config};
    Fill(&lazy, 0, Learner::IndexBuild::kLazy);
    constexpr int kThreads = 4;
    constexpr std::size_t kQueries = 6;
    std::vector<std::vector<Classification>> got(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (std::size_t k = 0; k < kQueries; ++k) {
          const std::size_t q = (k + t * 3) % samples.size();  // threads start on different queries
          auto c = lazy.Classify(samples[q].rep);
          got[t].push_back(c.ok() ? *c : Classification{});
        }
      });
    }
    for (auto& th : threads) th.join();
    EXPECT_EQ(lazy.IndexedCount(), lazy.size());  // every tree built (once: call_once)
    for (int t = 0; t < kThreads; ++t) {
      ASSERT_EQ(got[t].size(), kQueries);
      for (std::size_t k = 0; k < kQueries; ++k) {
        const std::size_t q = (k + t * 3) % samples.size();
        ExpectSame(got[t][k], reference[q],
                   "round " + std::to_string(round) + " thread " + std::to_string(t));
      }
    }
  }
}

}  // namespace
}  // namespace affordance::core
