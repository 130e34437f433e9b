// The blob codec: exact round trips, and safety on truncated, flipped and hostile input.
#include "storage/representation_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::ExpectSameRepresentation;
using testing::MakeRepresentation;

core::Representation RoundTrip(const core::Representation& r) {
  core::Representation decoded;
  for (const auto& blob : EncodeRepresentation(r)) {
    core::Status status = DecodeInto(blob.kind, blob.bytes, blob.format_version, &decoded);
    EXPECT_TRUE(status.ok()) << status.ToString();
  }
  return decoded;
}

TEST(RepresentationCodec, RoundTripsEveryPrimitiveType) {
  const core::Representation r = MakeRepresentation(1);
  ASSERT_EQ(r.primitives.size(), 4u);  // plane, sphere, cylinder, cone
  ExpectSameRepresentation(r, RoundTrip(r));
}

TEST(RepresentationCodec, RoundTripsEmptyAndSpecialValuesBitExactly) {
  EXPECT_TRUE(RoundTrip(core::Representation{}).cloud.empty());
  core::Representation r;
  r.descriptor = {-0.f, std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()};
  const auto decoded = RoundTrip(r);
  ASSERT_EQ(decoded.descriptor.size(), 4u);
  EXPECT_TRUE(std::signbit(decoded.descriptor[0]));
  EXPECT_EQ(decoded.descriptor, r.descriptor);
}

TEST(RepresentationCodec, EncodingIsLittleEndian) {
  const std::string bytes = EncodeDescriptor({1.0f});  // count 1, then 0x3F800000
  EXPECT_EQ(bytes, std::string("\x01\x00\x00\x00\x00\x00\x80\x3F", 8));
}

TEST(RepresentationCodec, EveryTruncationIsDataLoss) {
  const core::Representation r = MakeRepresentation(2, 20);
  for (const auto& blob : EncodeRepresentation(r)) {
    for (std::size_t length = 0; length < blob.bytes.size(); ++length) {
      core::Representation out;
      core::Status status = DecodeInto(blob.kind, std::string_view(blob.bytes).substr(0, length),
                                       blob.format_version, &out);
      ASSERT_EQ(status.code(), core::StatusCode::kDataLoss)
          << BlobKindName(blob.kind) << " truncated to " << length;
    }
  }
}

TEST(RepresentationCodec, TrailingBytesAreDataLoss) {
  const std::string bytes = EncodeCloud({core::Point(1, 2, 3)}) + "x";
  EXPECT_EQ(DecodeCloud(bytes, 1).status().code(), core::StatusCode::kDataLoss);
}

TEST(RepresentationCodec, HugeCountsAreRefusedBeforeAllocating) {
  const std::string huge("\xFF\xFF\xFF\xFF", 4);
  EXPECT_EQ(DecodeCloud(huge + "0123456789ab", 1).status().code(), core::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeDescriptor(huge, 1).status().code(), core::StatusCode::kDataLoss);
  EXPECT_EQ(DecodePrimitives(huge, 1).status().code(), core::StatusCode::kDataLoss);
  // One primitive whose coefficient count is huge.
  EXPECT_EQ(
      DecodePrimitives(std::string("\x01\x00\x00\x00\x00", 5) + huge + std::string(64, '\0'), 1)
          .status()
          .code(),
      core::StatusCode::kDataLoss);
}

TEST(RepresentationCodec, UnknownPrimitiveTypeIsDataLoss) {
  core::Representation r = MakeRepresentation(3, 10);
  std::string bytes = EncodePrimitives(r.primitives);
  bytes[4] = 9;  // the first primitive's type byte
  EXPECT_EQ(DecodePrimitives(bytes, 1).status().code(), core::StatusCode::kDataLoss);
}

TEST(RepresentationCodec, NewerFormatVersionIsFailedPrecondition) {
  const std::string bytes = EncodeCloud({});
  auto decoded = DecodeCloud(bytes, 2);
  EXPECT_EQ(decoded.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(decoded.status().message().find("newer than this binary"), std::string::npos);
  EXPECT_EQ(DecodeCloud(bytes, 0).status().code(), core::StatusCode::kDataLoss);
}

// Random flips and random garbage: decoding may succeed or fail, but always with a Status.
TEST(RepresentationCodec, GarbageNeverCrashes) {
  std::mt19937 rng(11);
  const core::Representation r = MakeRepresentation(4, 30);
  int failures = 0;
  for (const auto& blob : EncodeRepresentation(r)) {
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = blob.bytes;
      for (int flips = 1 + static_cast<int>(rng() % 4); flips > 0; --flips) {
        bytes[rng() % bytes.size()] ^= static_cast<char>(1u << (rng() % 8));
      }
      core::Representation out;
      core::Status status = DecodeInto(blob.kind, bytes, blob.format_version, &out);
      if (!status.ok()) {
        ++failures;
        EXPECT_EQ(status.code(), core::StatusCode::kDataLoss) << status.ToString();
      }
      std::string garbage(rng() % 200, '\0');
      for (char& c : garbage) c = static_cast<char>(rng());
      status = DecodeInto(blob.kind, garbage, blob.format_version, &out);
      if (!status.ok()) {
        EXPECT_EQ(status.code(), core::StatusCode::kDataLoss);
      }
    }
  }
  EXPECT_GT(failures, 0);  // flips of counts and types must be detected by the decoder itself
}

TEST(LearnerStateCodec, RoundTrips) {
  LearnerState state;
  state.class_counts[{"graspable"}] = 3;
  state.class_counts[{"graspable", "liftable"}] = 7;
  state.class_counts[{""}] = 1;  // odd but representable
  state.taught = 11;
  auto decoded = DecodeLearnerState(EncodeLearnerState(state));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->class_counts, state.class_counts);
  EXPECT_EQ(decoded->taught, 11);
}

TEST(LearnerStateCodec, CorruptionIsDataLoss) {
  LearnerState state;
  state.class_counts[{"pushable"}] = 2;
  state.taught = 2;
  const std::string bytes = EncodeLearnerState(state);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string flipped = bytes;
    flipped[i] ^= 0x10;
    auto decoded = DecodeLearnerState(flipped);
    EXPECT_FALSE(decoded.ok()) << "flip at " << i;
    auto truncated = DecodeLearnerState(std::string_view(bytes).substr(0, i));
    EXPECT_EQ(truncated.status().code(), core::StatusCode::kDataLoss) << "length " << i;
  }
}

}  // namespace
}  // namespace affordance::storage
