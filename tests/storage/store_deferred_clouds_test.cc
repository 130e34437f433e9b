// Start-up without the clouds, on each backend (the shared suite's fixture): LoadAllWithoutClouds
// answers LoadAll's instances without their clouds, LoadClouds pages through exactly LoadAll's
// clouds, and a damaged cloud is found when its cloud is read.
#include <gtest/gtest.h>

#include "storage/knowledge_store.h"
#include "tests/storage/store_backend.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
using testing::MakeInstance;

class DeferredClouds : public testing::StoreBackend {};

TEST_P(DeferredClouds, LoadAllWithoutCloudsIsLoadAllButTheClouds) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  CommitOrDie(*store, MakeInstance(1, {"graspable"}, 300));
  const auto removed = CommitOrDie(*store, MakeInstance(2, {"pushable"}, 120));
  CommitOrDie(*store, MakeInstance(3, {"rollable", "graspable"}, 0));  // an empty cloud
  CommitOrDie(*store, MakeInstance(4, {"pushable"}, 45));
  ASSERT_TRUE(store->Remove({removed}).ok());

  auto all = store->LoadAll();
  auto light = store->LoadAllWithoutClouds();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_TRUE(light.ok()) << light.status().ToString();
  ASSERT_EQ(light->size(), 3u);
  ASSERT_EQ(light->size(), all->size());
  for (std::size_t i = 0; i < all->size(); ++i) {
    const StoredInstance& full = (*all)[i];
    const StoredInstance& without = (*light)[i];
    EXPECT_EQ(without.instance.id, full.instance.id);
    EXPECT_EQ(without.instance.labels, full.instance.labels);
    EXPECT_EQ(without.metadata.created_unix_ms, full.metadata.created_unix_ms);
    EXPECT_TRUE(without.instance.representation.cloud.empty());
    EXPECT_EQ(without.stored_cloud_points, full.instance.representation.cloud.size());
    core::Representation expected = full.instance.representation;
    expected.cloud.clear();
    testing::ExpectSameRepresentation(expected, without.instance.representation);
  }
  EXPECT_EQ((*light)[0].stored_cloud_points, 300u);
  EXPECT_EQ((*light)[1].stored_cloud_points, 0u);
}

TEST_P(DeferredClouds, LoadCloudsPagesThroughEveryCloudInIdOrder) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    CommitOrDie(*store, MakeInstance(seed, {"graspable"}, 50 * seed));
  }
  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok());
  std::vector<std::pair<core::InstanceId, core::Points>> paged;
  int pages = 0;
  for (core::InstanceId after = 0;;) {
    auto page = store->LoadClouds(after, 2);
    ASSERT_TRUE(page.ok()) << page.status().ToString();
    if (page->empty()) break;
    EXPECT_LE(page->size(), 2u);
    ++pages;
    after = page->back().first;
    for (auto& entry : *page) paged.push_back(std::move(entry));
  }
  EXPECT_EQ(pages, 3);
  ASSERT_EQ(paged.size(), all->size());
  for (std::size_t i = 0; i < paged.size(); ++i) {
    EXPECT_EQ(paged[i].first, (*all)[i].instance.id);
    EXPECT_EQ(paged[i].second, (*all)[i].instance.representation.cloud);
  }
  auto rest = store->LoadClouds((*all)[2].instance.id, 0);  // 0: no limit
  ASSERT_TRUE(rest.ok());
  ASSERT_EQ(rest->size(), 2u);
  EXPECT_EQ(rest->front().first, (*all)[3].instance.id);
}

TEST_P(DeferredClouds, ADamagedCloudIsFoundWhenItsCloudIsRead) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  const auto id = CommitOrDie(*store, MakeInstance(2, {"pushable"}));
  ExecRaw("UPDATE representations SET crc32 = crc32 + 1 WHERE kind = 'cloud' AND instance_id = " +
          std::to_string(id));
  EXPECT_TRUE(store->LoadAllWithoutClouds().ok());  // its blob is not read
  auto clouds = store->LoadClouds(0, 100);
  ASSERT_EQ(clouds.status().code(), core::StatusCode::kDataLoss);
  EXPECT_NE(clouds.status().message().find("instance " + std::to_string(id) +
                                           ": 'cloud' blob fails its CRC32 check"),
            std::string::npos)
      << clouds.status().message();

  // A missing cloud row is missing either way.
  ExecRaw("DELETE FROM representations WHERE kind = 'cloud' AND instance_id = " +
          std::to_string(id));
  auto light = store->LoadAllWithoutClouds();
  ASSERT_EQ(light.status().code(), core::StatusCode::kDataLoss);
  EXPECT_NE(light.status().message().find("no 'cloud' representation stored"), std::string::npos)
      << light.status().message();
}

INSTANTIATE_TEST_SUITE_P(Backends, DeferredClouds, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace affordance::storage
