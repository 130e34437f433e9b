// Support relations between segments (core/scene/support_contact.h) on point sets built around a
// known support plane (z = 0, up +z), and the occlusion merge refusing a pair in contact.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/occlusion_merge.h"
#include "core/scene/support_contact.h"

namespace affordance::core::scene_internal {
namespace {

struct Segments {
  Points points;
  std::vector<std::vector<std::uint32_t>> members;
  // A vertical column of points at (x, y), heights z0..z1 every 5 mm, into segment s.
  void Column(float x, float y, float z0, float z1, std::size_t s) {
    if (members.size() <= s) members.resize(s + 1);
    for (float z = z0; z <= z1 + 1e-4f; z += 0.005f) {
      points.push_back({x, y, z});
      members[s].push_back(static_cast<std::uint32_t>(points.size() - 1));
    }
  }
};

// The table: z = 0, normal +z (SupportPlane's defaults).
SupportPlane Table() { return SupportPlane{}; }

TEST(SupportContacts, AMugOnABookRestsOnItATopFaceOnItsSidesDoesNot) {
  Segments s;
  for (int i = 0; i < 20; ++i) {
    s.Column(0.01f * i, 0, 0.03f, 0.03f, 0);     // 0: a book's top face at 3 cm
    s.Column(0.01f * i, 0.3f, 0.0f, 0.03f, 1);   // 1: another book's front, 0..3 cm
    s.Column(0.01f * i, 0.3f, 0.03f, 0.03f, 2);  // 2: that book's top face, cut from it
  }
  for (int i = 0; i < 8; ++i) s.Column(0.05f + 0.01f * i, 0, 0.03f, 0.13f, 3);  // 3: a mug on 0
  const SupportContacts contacts(s.points, s.members, Table(), 0.01f);
  EXPECT_TRUE(contacts.RestsOn(3, 0));
  EXPECT_FALSE(contacts.RestsOn(0, 3));
  EXPECT_TRUE(contacts.InContact(0, 3));
  EXPECT_FALSE(contacts.InContact(1, 2)) << "a face of the same book rises above nothing";
  const SupportContacts off(s.points, s.members, Table(), 0.0f);
  EXPECT_FALSE(off.InContact(0, 3));
}

// A 40 x 20 organized frame: segment 0 (u < 15) and segment 1 (u >= 25) on one surface 1 m away,
// an occluder (segment 2) 20 cm nearer between them. Every row votes to join 0 and 1.
TEST(SupportContacts, TheOcclusionMergeKeepsAPairInContactApart) {
  Cloud cloud;
  cloud.width = 40;
  cloud.height = 20;
  std::vector<std::vector<std::uint32_t>> segments(3);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) {
      const float z = u >= 15 && u < 25 ? 0.8f : 1.0f;
      cloud.points.push_back({(u - 20) * 0.005f * z, (v - 10) * 0.005f * z, z});
      segments[u < 15 ? 0 : u < 25 ? 2 : 1].push_back(static_cast<std::uint32_t>(v * 40 + u));
    }
  }
  const OcclusionMergeOptions options;
  const std::vector<std::uint32_t> joined = OcclusionGroups(cloud, segments, options);
  EXPECT_EQ(joined[1], 0u);
  EXPECT_EQ(joined[2], 2u);
  const auto apart = [](std::uint32_t a, std::uint32_t b) { return a + b == 1; };
  const std::vector<std::uint32_t> kept = OcclusionGroups(cloud, segments, options, apart);
  EXPECT_EQ(kept[1], 1u);
}

}  // namespace
}  // namespace affordance::core::scene_internal
