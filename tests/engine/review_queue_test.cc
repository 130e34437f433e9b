// engine::ReviewQueue on a real SQLite store: the item encoding round-trips, the bounds evict the
// oldest, the queue survives a reopen, and an unreadable item is dropped with a warning; its
// writer thread (engine::ReviewWriter) keeps the offered items in order and loses none on Stop.
#include "engine/review_queue.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/learning/open_set.h"
#include "engine/review_writer.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {
namespace {

ReviewItem MakeItem(int points, const std::string& answer) {
  ReviewItem item;
  item.summary.created_unix_ms = 1765900000123;
  item.summary.answer = answer;
  item.summary.nearest_label = "box";
  item.summary.confidence = 0.3125;
  item.summary.origin = "scene object 2";
  item.summary.guesses = {{"box", 0.625}, {"cylinder", 0.375}};
  for (int i = 0; i < points; ++i)
    item.cloud.points.emplace_back(0.001f * i, -0.002f * i, 0.5f + 0.0001f * i);
  item.cloud.width = static_cast<std::uint32_t>(points);
  return item;
}

class ReviewQueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("review_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    Reopen();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void Reopen() {
    store_.reset();
    auto store = storage::KnowledgeStore::Open((dir_ / "kb.db").string());
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = std::move(store).value();
  }

  std::vector<std::int64_t> Ids(const ReviewQueue& queue) const {
    std::vector<std::int64_t> ids;
    for (const ReviewSummary& s : queue.List()) ids.push_back(s.id);
    return ids;
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::KnowledgeStore> store_;
  server::ReviewConfig config_;
};

TEST(ReviewItemCodec, RoundTripsEveryFieldAndThePoints) {
  ReviewItem item = MakeItem(50, "unknown");
  item.summary.id = 7;
  const std::string bytes = EncodeReviewItem(item);
  auto decoded = DecodeReviewItem(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  const ReviewSummary& s = decoded->summary;
  EXPECT_EQ(s.id, 7);
  EXPECT_EQ(s.created_unix_ms, 1765900000123);
  EXPECT_EQ(s.answer, "unknown");
  EXPECT_EQ(s.nearest_label, "box");
  EXPECT_DOUBLE_EQ(s.confidence, 0.3125);
  EXPECT_EQ(s.origin, "scene object 2");
  ASSERT_EQ(s.guesses.size(), 2u);
  EXPECT_EQ(s.guesses[1].label, "cylinder");
  EXPECT_DOUBLE_EQ(s.guesses[1].score, 0.375);
  EXPECT_EQ(s.points, 50u);
  EXPECT_EQ(s.bytes, bytes.size());
  ASSERT_EQ(decoded->cloud.size(), item.cloud.size());
  for (std::size_t i = 0; i < item.cloud.size(); ++i)
    EXPECT_EQ(decoded->cloud.points[i], item.cloud.points[i]) << i;
  EXPECT_EQ(DecodeReviewItem("garbage").status().code(), core::StatusCode::kDataLoss);
  EXPECT_FALSE(DecodeReviewItem(bytes.substr(0, bytes.size() / 2)).ok());  // truncated PCD
}

TEST_F(ReviewQueueTest, UncertainMeansRejectedOrBelowTheConfiguredConfidence) {
  ReviewQueue queue(config_, store_.get());
  core::OpenSetAnswer answer;
  answer.confidence = 0.9;
  EXPECT_FALSE(queue.Uncertain(answer));
  answer.confidence = 0.4;
  EXPECT_TRUE(queue.Uncertain(answer));
  answer.confidence = 0.9;
  answer.rejected = true;
  EXPECT_TRUE(queue.Uncertain(answer));
  server::ReviewConfig off = config_;
  off.enabled = false;
  EXPECT_FALSE(ReviewQueue(off, store_.get()).Uncertain(answer));
}

TEST_F(ReviewQueueTest, KeepsTheNewestWithinTheEntryBoundAndForgetsTheEvictedInTheStore) {
  config_.max_entries = 3;
  ReviewQueue queue(config_, store_.get());
  for (int i = 0; i < 5; ++i) {
    auto id = queue.Add(MakeItem(20 + i, "unknown"));
    ASSERT_TRUE(id.ok()) << id.status().ToString();
    EXPECT_EQ(*id, i + 1);
  }
  EXPECT_EQ(Ids(queue), (std::vector<std::int64_t>{3, 4, 5}));
  EXPECT_EQ(queue.Get(1).status().code(), core::StatusCode::kNotFound);
  EXPECT_EQ(*store_->GetMarker("review/1"), "");  // evicted items leave the store too
  auto newest = queue.Get(5);
  ASSERT_TRUE(newest.ok());
  EXPECT_EQ(newest->cloud.size(), 24u);
}

TEST_F(ReviewQueueTest, KeepsWithinTheByteBoundAndRefusesAnItemLargerThanIt) {
  const std::size_t one = EncodeReviewItem(MakeItem(200, "unknown")).size();
  config_.max_bytes = 2 * one + one / 2;  // room for two
  ReviewQueue queue(config_, store_.get());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(queue.Add(MakeItem(200, "unknown")).ok());
  EXPECT_EQ(Ids(queue), (std::vector<std::int64_t>{3, 4}));
  EXPECT_LE(queue.bytes(), config_.max_bytes);
  EXPECT_EQ(queue.Add(MakeItem(2000, "unknown")).status().code(),
            core::StatusCode::kResourceExhausted);
  EXPECT_EQ(Ids(queue), (std::vector<std::int64_t>{3, 4}));  // a refused item evicts nothing
}

TEST_F(ReviewQueueTest, SurvivesAReopenAndContinuesItsIds) {
  {
    ReviewQueue queue(config_, store_.get());
    ASSERT_TRUE(queue.Add(MakeItem(30, "unknown")).ok());
    ASSERT_TRUE(queue.Add(MakeItem(40, "box")).ok());
    ASSERT_TRUE(queue.Remove(1).ok());
    EXPECT_EQ(queue.Remove(1).code(), core::StatusCode::kNotFound);
  }
  Reopen();
  ReviewQueue reopened(config_, store_.get());
  auto warning = reopened.Load();
  ASSERT_TRUE(warning.ok()) << warning.status().ToString();
  EXPECT_EQ(*warning, "");
  EXPECT_EQ(Ids(reopened), (std::vector<std::int64_t>{2}));
  EXPECT_EQ(reopened.List().front().answer, "box");
  EXPECT_EQ(reopened.List().front().points, 40u);
  auto added = reopened.Add(MakeItem(10, "unknown"));
  ASSERT_TRUE(added.ok());
  EXPECT_EQ(*added, 3);  // ids are never reused
}

TEST_F(ReviewQueueTest, AnUnreadableItemIsDroppedWithAWarningNamingIt) {
  {
    ReviewQueue queue(config_, store_.get());
    ASSERT_TRUE(queue.Add(MakeItem(30, "unknown")).ok());
    ASSERT_TRUE(queue.Add(MakeItem(40, "unknown")).ok());
  }
  ASSERT_TRUE(store_->SetMarker("review/1", "affordance-review 1\nid 1\n\nnot a pcd").ok());
  ReviewQueue reopened(config_, store_.get());
  auto warning = reopened.Load();
  ASSERT_TRUE(warning.ok());
  EXPECT_NE(warning->find("review/1"), std::string::npos) << *warning;
  EXPECT_EQ(Ids(reopened), (std::vector<std::int64_t>{2}));
  ReviewQueue again(config_, store_.get());  // the index no longer names it
  ASSERT_TRUE(again.Load().ok());
  EXPECT_EQ(*again.Load(), "");
}

TEST_F(ReviewQueueTest, ADetachedQueueIsUnavailable) {
  ReviewQueue queue(config_, store_.get());
  queue.Detach();
  EXPECT_EQ(queue.Add(MakeItem(10, "unknown")).status().code(), core::StatusCode::kUnavailable);
  EXPECT_EQ(queue.Load().status().code(), core::StatusCode::kUnavailable);
}

TEST_F(ReviewQueueTest, TheWriterKeepsOfferedItemsInOrderAndStopWritesWhatIsWaiting) {
  {
    ReviewQueue queue(config_, store_.get());
    ReviewWriter writer(&queue, 8);
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(writer.Offer(MakeItem(10 + i, "unknown")));
    writer.WaitForPending();
    EXPECT_EQ(Ids(queue), (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
    EXPECT_EQ(queue.Get(5)->cloud.size(), 14u);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(writer.Offer(MakeItem(50, "box")));
    writer.Stop();  // no wait: Stop itself writes the three still waiting
    EXPECT_FALSE(writer.Offer(MakeItem(10, "unknown")));
    EXPECT_EQ(writer.dropped(), 1u);
  }
  Reopen();
  ReviewQueue reopened(config_, store_.get());
  ASSERT_TRUE(reopened.Load().ok());
  EXPECT_EQ(Ids(reopened), (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST_F(ReviewQueueTest, TheWriterDropsOffersBeyondItsBoundAndLogsFailedWrites) {
  ReviewQueue queue(config_, store_.get());
  ReviewWriter full(&queue, 0);  // no room at all: every offer is refused
  EXPECT_FALSE(full.Offer(MakeItem(10, "unknown")));
  EXPECT_FALSE(full.Offer(MakeItem(10, "unknown")));
  EXPECT_EQ(full.dropped(), 2u);
  queue.Detach();  // a write that fails (the store is closed) is logged, and the writer goes on
  ReviewWriter writer(&queue, 4);
  EXPECT_TRUE(writer.Offer(MakeItem(10, "unknown")));
  writer.WaitForPending();
  EXPECT_TRUE(queue.List().empty());
  EXPECT_TRUE(writer.Offer(MakeItem(10, "unknown")));
  writer.WaitForPending();
  EXPECT_EQ(writer.dropped(), 0u);
}

}  // namespace
}  // namespace affordance::engine
