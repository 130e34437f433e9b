#pragma once
// Helpers of the storage suites: unique temporary database paths, synthetic representations
// with every primitive type, field-by-field comparison, and a raw SQLite connection for
// tampering with a file behind the store's back.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/learning/instance.h"
#include "storage/knowledge_store.h"

namespace affordance::storage::testing {

// A database path unique to this process and test; removes the file and its WAL/SHM at the end.
class TempDatabase {
 public:
  TempDatabase() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->name()) : "x";
    for (char& c : name) c = c == '/' ? '_' : c;  // parameterised tests: "Name/param"
    path_ = ::testing::TempDir() + "affordance_storage_" + std::to_string(::getpid()) + "_" + name +
            "_" + std::to_string(counter++) + ".db";
    Remove(path_);
  }
  ~TempDatabase() { Remove(path_); }
  const std::string& path() const { return path_; }
  static void Remove(const std::string& path) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::remove((path + suffix).c_str());
  }

 private:
  std::string path_;
};

// Deterministic representation: `points` cloud points, one primitive of every type (with PCL's
// coefficient counts), a 33-float descriptor.
inline core::Representation MakeRepresentation(unsigned seed, std::size_t points = 300) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  auto point = [&] { return core::Point(u(rng), u(rng), u(rng)); };
  core::Representation r;
  for (std::size_t i = 0; i < points; ++i) r.cloud.push_back(point());
  const std::pair<core::PrimitiveType, int> types[] = {{core::PrimitiveType::kPlane, 4},
                                                       {core::PrimitiveType::kSphere, 4},
                                                       {core::PrimitiveType::kCylinder, 7},
                                                       {core::PrimitiveType::kCone, 7}};
  for (const auto& [type, coefficients] : types) {
    core::Primitive p;
    p.type = type;
    for (int c = 0; c < coefficients; ++c) p.coefficients.push_back(u(rng));
    p.inliers = static_cast<int>(rng() % 1000);
    p.area_m2 = u(rng) + 1.f;
    p.volume_m3 = type == core::PrimitiveType::kPlane ? 0.f : u(rng) + 1.f;
    p.centroid = point();
    p.extent_m = point().cwiseAbs();
    for (std::size_t i = 0; i < points / 10 + 1; ++i) p.points.push_back(point());
    r.primitives.push_back(p);
  }
  for (int i = 0; i < 33; ++i) r.descriptor.push_back(u(rng));
  return r;
}

inline void ExpectSameRepresentation(const core::Representation& expected,
                                     const core::Representation& actual) {
  EXPECT_EQ(actual.cloud, expected.cloud);
  ASSERT_EQ(actual.primitives.size(), expected.primitives.size());
  for (std::size_t i = 0; i < expected.primitives.size(); ++i) {
    const auto& e = expected.primitives[i];
    const auto& a = actual.primitives[i];
    EXPECT_EQ(a.type, e.type) << "primitive " << i;
    EXPECT_EQ(a.coefficients, e.coefficients) << "primitive " << i;
    EXPECT_EQ(a.inliers, e.inliers);
    EXPECT_EQ(a.area_m2, e.area_m2);
    EXPECT_EQ(a.volume_m3, e.volume_m3);
    EXPECT_EQ(a.centroid, e.centroid);
    EXPECT_EQ(a.extent_m, e.extent_m);
    EXPECT_EQ(a.points, e.points);
  }
  EXPECT_EQ(actual.descriptor, expected.descriptor);
  EXPECT_EQ(actual.tree, nullptr);  // the index is rebuilt by the caller, never stored
}

inline core::Instance MakeInstance(unsigned seed, std::vector<std::string> labels,
                                   std::size_t points = 300) {
  core::Instance instance;
  instance.labels = std::move(labels);
  instance.representation = MakeRepresentation(seed, points);
  return instance;
}

inline core::TeachPlan StorePlan(int attempts = 0, int successes = 0) {
  core::TeachPlan plan;
  plan.store = true;
  plan.new_record = {attempts, successes};
  return plan;
}

inline core::InstanceId CommitOrDie(KnowledgeStore& store, const core::Instance& instance,
                                    const core::TeachPlan& plan = StorePlan(),
                                    const InstanceMetadata& metadata = {},
                                    const LearnerState& state = {}) {
  auto id = store.CommitTeach(plan, instance, metadata, state);
  EXPECT_TRUE(id.ok()) << id.status().ToString();
  return id.ok() ? *id : 0;
}

// A raw connection to tamper with a file (tests only). Fails the test on any SQL error.
class RawDatabase {
 public:
  explicit RawDatabase(const std::string& path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK);
    sqlite3_busy_timeout(db_, 5000);
  }
  ~RawDatabase() { sqlite3_close_v2(db_); }
  RawDatabase(const RawDatabase&) = delete;
  RawDatabase& operator=(const RawDatabase&) = delete;

  sqlite3* get() const { return db_; }
  void Exec(const std::string& sql) {
    char* error = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
        << sql << ": " << (error ? error : "");
    sqlite3_free(error);
  }
  std::int64_t QueryInt(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    std::int64_t value = -1;
    if (s != nullptr && sqlite3_step(s) == SQLITE_ROW) value = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return value;
  }
  std::string Blob(core::InstanceId id, const std::string& kind) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "SELECT data FROM representations WHERE instance_id=? AND kind=?", -1,
                       &s, nullptr);
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_text(s, 2, kind.c_str(), -1, SQLITE_TRANSIENT);
    std::string data;
    if (sqlite3_step(s) == SQLITE_ROW) {
      const auto* bytes = static_cast<const char*>(sqlite3_column_blob(s, 0));
      data.assign(bytes ? bytes : "", static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
    }
    sqlite3_finalize(s);
    return data;
  }
  // Replaces a blob; the stored CRC is replaced too when `crc` is given.
  void SetBlob(core::InstanceId id, const std::string& kind, const std::string& data,
               std::optional<std::uint32_t> crc = std::nullopt) {
    sqlite3_stmt* s = nullptr;
    const char* sql = crc ? "UPDATE representations SET data=?3, crc32=?4 WHERE instance_id=?1 "
                            "AND kind=?2"
                          : "UPDATE representations SET data=?3 WHERE instance_id=?1 AND kind=?2";
    ASSERT_EQ(sqlite3_prepare_v2(db_, sql, -1, &s, nullptr), SQLITE_OK);
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_text(s, 2, kind.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    if (crc) sqlite3_bind_int64(s, 4, *crc);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    EXPECT_EQ(sqlite3_changes(db_), 1);
    sqlite3_finalize(s);
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace affordance::storage::testing
