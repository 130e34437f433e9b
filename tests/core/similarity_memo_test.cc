// SimilarityMemo: a pair is scored once and its answer returned thereafter, pairs are ordered
// (ICP aligns the query onto the instance, not the reverse), representations without trees are
// never memoised; and the reference: a cross-validation of every memoised similarity x learner
// (ICP, and ICP as the cascade's rerank) on the real mOSD objects of tests/data/osd_sample answers
// exactly as it does without the memo (accuracy, confusion, every confidence, every miss).
#include "core/similarity/similarity_memo.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/io/manifest.h"
#include "core/similarity/similarity.h"

namespace affordance::core {
namespace {

std::shared_ptr<const KdTree> Tree(float x) {
  return std::make_shared<const KdTree>(Points{Point(x, 0, 0), Point(x, 1, 0), Point(x, 0, 1)});
}

TEST(SimilarityMemo, ScoresEachOrderedPairOnce) {
  SimilarityMemo memo;
  const auto a = Tree(0), b = Tree(1);
  int scored = 0;
  const auto score = [&scored](double value) {
    return [&scored, value] {
      ++scored;
      return value;
    };
  };
  EXPECT_EQ(memo.Get(0, a, b, score(0.25)), 0.25);
  EXPECT_EQ(memo.Get(0, a, b, score(0.75)), 0.25);  // the memoised answer, not scored again
  EXPECT_EQ(scored, 1);
  EXPECT_EQ(memo.Get(0, b, a, score(0.5)), 0.5);      // the reverse pair is another pair
  EXPECT_EQ(memo.Get(1, a, b, score(0.125)), 0.125);  // and so is another similarity
  EXPECT_EQ(scored, 3);
  EXPECT_EQ(memo.size(), 3u);
  EXPECT_EQ(memo.hits(), 1u);
}

TEST(SimilarityMemo, PairsWithoutTreesAreScoredEveryTime) {
  SimilarityMemo memo;
  int scored = 0;
  const auto score = [&scored] { return ++scored * 0.1; };
  EXPECT_DOUBLE_EQ(memo.Get(0, nullptr, Tree(0), score), 0.1);
  EXPECT_DOUBLE_EQ(memo.Get(0, nullptr, Tree(0), score), 0.2);
  EXPECT_DOUBLE_EQ(memo.Get(0, Tree(0), nullptr, score), 0.3);
  EXPECT_EQ(memo.size(), 0u);
  EXPECT_EQ(memo.hits(), 0u);
}

std::vector<Sample> OsdSample() {
  const std::string dir = std::string(TEST_DATA_DIR) + "/osd_sample/";
  std::vector<ManifestEntry> entries;
  for (const char* list : {"manifest.csv", "heldout.csv"}) {
    auto read = ReadManifest(dir + list);
    EXPECT_TRUE(read.ok()) << list;
    if (read.ok()) entries.insert(entries.end(), read->begin(), read->end());
  }
  return DescribeAll(entries, EvalOptions{}, nullptr);
}

TEST(SimilarityMemo, ThePairsAnswerAsScoredAgain) {
  const std::vector<Sample> samples = OsdSample();
  ASSERT_GE(samples.size(), 2u);
  const Representation &a = samples[0].representation, &b = samples[4].representation;
  SimilarityConfig plain, memoised;
  memoised.memo = std::make_shared<SimilarityMemo>();
  for (SimilarityKind kind : {SimilarityKind::kIcp, SimilarityKind::kPrimGeomHeuristic}) {
    const double ab = Similarity(kind, a, b, plain), ba = Similarity(kind, b, a, plain);
    EXPECT_EQ(Similarity(kind, a, b, memoised), ab) << SimilarityKindName(kind);
    EXPECT_EQ(Similarity(kind, b, a, memoised), ba) << SimilarityKindName(kind);
    EXPECT_EQ(Similarity(kind, a, b, memoised), ab) << SimilarityKindName(kind);
  }
  EXPECT_NE(Similarity(SimilarityKind::kIcp, a, b, plain),
            Similarity(SimilarityKind::kIcp, b, a, plain));  // order matters: kept apart
  EXPECT_EQ(memoised.memo->size(), 4u);
  EXPECT_EQ(memoised.memo->hits(), 2u);
}

void ExpectSameReport(const EvalReport& memoised, const EvalReport& plain, const std::string& row) {
  EXPECT_EQ(memoised.correct, plain.correct) << row;
  EXPECT_EQ(memoised.stored, plain.stored) << row;
  EXPECT_EQ(memoised.confusion, plain.confusion) << row;
  ASSERT_EQ(memoised.outcomes.size(), plain.outcomes.size()) << row;
  for (std::size_t i = 0; i < plain.outcomes.size(); ++i) {
    EXPECT_EQ(memoised.outcomes[i].path, plain.outcomes[i].path) << row;
    EXPECT_EQ(memoised.outcomes[i].confidence, plain.outcomes[i].confidence) << row;
    EXPECT_EQ(memoised.outcomes[i].rejected, plain.outcomes[i].rejected) << row;
    EXPECT_EQ(memoised.outcomes[i].novelty_ratio, plain.outcomes[i].novelty_ratio) << row;
    EXPECT_EQ(memoised.outcomes[i].agreement, plain.outcomes[i].agreement) << row;
  }
  ASSERT_EQ(memoised.misclassified.size(), plain.misclassified.size()) << row;
  for (std::size_t i = 0; i < plain.misclassified.size(); ++i)
    EXPECT_EQ(memoised.misclassified[i].path, plain.misclassified[i].path) << row;
}

TEST(SimilarityMemo, CrossValidationAnswersAsWithoutIt) {
  const std::vector<Sample> samples = OsdSample();
  ASSERT_EQ(samples.size(), 12u);
  const auto memo = std::make_shared<SimilarityMemo>();
  struct Method {
    SimilarityKind similarity, rerank;
  };
  for (const Method m : {Method{SimilarityKind::kIcp, SimilarityKind::kIcp},
                         Method{SimilarityKind::kCascade, SimilarityKind::kIcp}}) {
    for (LearnerKind learner :
         {LearnerKind::kIb1, LearnerKind::kIb2, LearnerKind::kIb3, LearnerKind::kKnn}) {
      EvalOptions options;
      options.learner.similarity = m.similarity;
      options.learner.rerank = m.rerank;
      options.learner.learner = learner;
      options.learner.shortlist = 4;
      options.learner.threads = 2;
      const std::string row =
          std::string(SimilarityKindName(m.similarity)) + " x " + LearnerKindName(learner);
      const StatusOr<EvalReport> plain = CrossValidate(samples, 3, options);
      options.learner.similarity_config.memo = memo;  // shared by every row, as `eval` does
      const StatusOr<EvalReport> memoised = CrossValidate(samples, 3, options);
      ASSERT_TRUE(plain.ok() && memoised.ok()) << row;
      ExpectSameReport(*memoised, *plain, row);
    }
  }
  // 12 objects: at most 12 x 11 ordered pairs, each aligned once.
  EXPECT_LE(memo->size(), 12u * 11);
  EXPECT_GT(memo->hits(), 4 * memo->size());
}

}  // namespace
}  // namespace affordance::core
