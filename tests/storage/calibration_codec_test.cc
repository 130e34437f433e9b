// The open-set calibration blob: what is encoded comes back exactly, through the real store's
// markers, and malformed blobs are DataLoss rather than a half-restored calibration.
#include "storage/calibration_codec.h"

#include <gtest/gtest.h>

#include "storage/knowledge_store.h"
#include "test_util.h"

namespace affordance::storage {
namespace {

StoredCalibration Sample() {
  StoredCalibration c;
  c.fingerprint = "knn cascade primgeom-heuristic 16 1 3 1 1 0.01 3";
  core::CalibrationRecord a;
  a.id = 7;
  a.held_out = {true, 0.123456789012345678, 1.0, true, "box", 0.25, {1, 2, 3}, 0.0625, 3};
  a.novel = {true, 1e-9, 0.6, false, "cylinder; with space", 0, {}};
  core::CalibrationRecord b;
  b.id = 9;  // a probe that found nothing to compare with
  c.records = {a, b};
  return c;
}

void ExpectEqual(const core::ProbeRecord& got, const core::ProbeRecord& want) {
  EXPECT_EQ(got.valid, want.valid);
  EXPECT_DOUBLE_EQ(got.nearest, want.nearest);
  EXPECT_DOUBLE_EQ(got.top_score, want.top_score);
  EXPECT_EQ(got.correct, want.correct);
  EXPECT_EQ(got.predicted, want.predicted);
  EXPECT_DOUBLE_EQ(got.admit_similarity, want.admit_similarity);
  EXPECT_EQ(got.depends, want.depends);
  EXPECT_EQ(got.surface, want.surface);  // infinity included (b: nothing to compare with)
  EXPECT_EQ(got.surface_nearest, want.surface_nearest);
}

TEST(CalibrationCodecTest, RoundTripsThroughTheStoresMarkers) {
  testing::TempDatabase db;
  const StoredCalibration want = Sample();
  {
    auto store = KnowledgeStore::Open(db.path());
    ASSERT_TRUE(store.ok()) << store.status().message();
    auto none = (*store)->GetMarker(kCalibrationStateKey);
    ASSERT_TRUE(none.ok());
    EXPECT_TRUE(none->empty());
    ASSERT_TRUE((*store)->SetMarker(kCalibrationStateKey, EncodeCalibration(want)).ok());
  }
  auto store = KnowledgeStore::Open(db.path());  // reopened: durable
  ASSERT_TRUE(store.ok());
  auto blob = (*store)->GetMarker(kCalibrationStateKey);
  ASSERT_TRUE(blob.ok() && !blob->empty());
  auto got = DecodeCalibration(*blob);
  ASSERT_TRUE(got.ok()) << got.status().message();
  EXPECT_EQ(got->fingerprint, want.fingerprint);
  ASSERT_EQ(got->records.size(), want.records.size());
  for (std::size_t i = 0; i < want.records.size(); ++i) {
    EXPECT_EQ(got->records[i].id, want.records[i].id);
    ExpectEqual(got->records[i].held_out, want.records[i].held_out);
    ExpectEqual(got->records[i].novel, want.records[i].novel);
  }
}

TEST(CalibrationCodecTest, MalformedBlobsAreDataLoss) {
  const std::string good = EncodeCalibration(Sample());
  for (const std::string& bad :
       {std::string(), std::string("something else 1\nfp\n"),
        std::string("affordance-calibration 99\nfp\n"),
        // records of the format before probes left out groups: re-probed, not misread
        std::string("affordance-calibration 1\nfp\n7 1 0.5 1 1 0 3:box 0 1 0.5 1 0 0 3:box 0\n"),
        // records without a nearest surface: re-probed
        std::string("affordance-calibration 2\nfp\n7 1 0.5 1 1 0 3:box 0 1 0.5 1 0 0 3:box 0\n"),
        std::string(
            "affordance-calibration 3\nfp\n7 1 0.5 1 1 0 3:box 0 nan 1 0 0 0 0 0: 0 inf 0\n"),
        good.substr(0, good.size() - 12), good + "7 1 0.5", good + "garbage"}) {
    EXPECT_EQ(DecodeCalibration(bad).status().code(), core::StatusCode::kDataLoss) << bad;
  }
}

}  // namespace
}  // namespace affordance::storage
