// Crash safety: a client teaches in a loop while the daemon is SIGKILLed at random moments, at
// least 50 times (AFFORDANCE_CRASH_KILLS overrides: the sanitizer suite uses fewer, see
// docs/RELIABILITY.md); the kill delays' seed is printed, AFFORDANCE_CRASH_SEED sets it. After
// every kill: PRAGMA integrity_check is ok, the restarted daemon lists every acknowledged Teach,
// and an instance nobody saw acknowledged is either absent or whole.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

std::string IntegrityCheck(const std::string& path) {
  sqlite3* db = nullptr;
  std::string result = "cannot open";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    result = "cannot prepare";
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &statement, nullptr) == SQLITE_OK) {
      result.clear();
      while (sqlite3_step(statement) == SQLITE_ROW) {
        result += reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
      }
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return result;
}

TEST(CrashSafety, AcknowledgedTeachesSurviveFiftySigkills) {
  const char* env = std::getenv("AFFORDANCE_CRASH_KILLS");
  const int kKills = env ? std::max(5, std::atoi(env)) : 50;
  constexpr int kClients = 2;
  TempDir dir;
  // Small clouds: a 2 cm voxel keeps each Teach short, so kills land in every phase of it.
  Daemon daemon(dir.path(),
                "seed_manifest: ''\nmetrics: {listen: ''}\n"
                "pipeline: {preprocess: {voxel_leaf_m: 0.02}}\n");
  const auto clouds = SampleClouds();
  ASSERT_FALSE(clouds.empty());
  // The kill delays come from one seed, printed (and on a failure, traced) so that a run can be
  // replayed with AFFORDANCE_CRASH_SEED.
  const char* seed_env = std::getenv("AFFORDANCE_CRASH_SEED");
  const unsigned seed =
      seed_env ? static_cast<unsigned>(std::strtoul(seed_env, nullptr, 10)) : 20240613u;
  std::printf("crash test: seed %u (AFFORDANCE_CRASH_SEED=%u replays its kill delays)\n", seed,
              seed);
  RecordProperty("seed", static_cast<int>(seed));
  SCOPED_TRACE("AFFORDANCE_CRASH_SEED=" + std::to_string(seed));
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> kill_after_ms(20, 400);

  std::set<std::int64_t> known;  // acknowledged, or found whole after a kill
  long acknowledged_total = 0, in_doubt_total = 0, recovered_in_doubt = 0;
  for (int kill = 0; kill <= kKills; ++kill) {
    daemon.Start();
    ASSERT_TRUE(daemon.WaitServing()) << "restart " << kill << "\n" << daemon.log();
    auto stub = daemon.Stub();
    grpc::Status listed;
    const std::vector<std::int64_t> ids = ListIds(*stub, &listed);
    ASSERT_TRUE(listed.ok()) << listed.error_message();
    const std::set<std::int64_t> present(ids.begin(), ids.end());
    for (std::int64_t id : known) ASSERT_TRUE(present.count(id)) << "lost acknowledged id " << id;
    for (std::int64_t id : present) {
      if (known.count(id)) continue;
      // Committed but never acknowledged (killed before the reply): it must be whole.
      v1::GetInstanceRequest get;
      get.set_id(id);
      v1::GetInstanceResponse instance;
      ASSERT_TRUE(stub->GetInstance(Deadline().get(), get, &instance).ok()) << id;
      ASSERT_EQ(instance.instance().labels_size(), 1);
      EXPECT_EQ(instance.instance().labels(0), "crash");
      EXPECT_GT(instance.instance().points(), 0);
      EXPECT_GT(instance.shape_descriptor_size(), 0);
      known.insert(id);
      ++recovered_in_doubt;
    }
    if (kill == kKills) break;

    std::mutex mutex;
    std::vector<std::int64_t> acked;
    std::atomic<int> in_doubt{0};
    std::atomic<bool> stop{false};
    std::atomic<int> unexpected{0};
    std::vector<std::thread> clients;
    for (int c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] {
        auto s = daemon.Stub();
        for (std::size_t n = c; !stop; n += kClients) {
          v1::TeachResponse response;
          const grpc::Status status = TeachBytes(*s, clouds[n % clouds.size()], "crash", &response);
          if (!status.ok()) {
            ++in_doubt;  // the kill came during (or before) this call
            if (status.error_code() != grpc::StatusCode::UNAVAILABLE) ++unexpected;
            return;
          }
          std::lock_guard lock(mutex);
          acked.push_back(response.id());
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms(random)));
    daemon.Kill();
    stop = true;
    for (auto& t : clients) t.join();
    EXPECT_EQ(unexpected.load(), 0) << "a Teach failed for another reason than the kill";
    for (std::int64_t id : acked) known.insert(id);
    acknowledged_total += static_cast<long>(acked.size());
    in_doubt_total += in_doubt;
    ASSERT_EQ(IntegrityCheck(daemon.store_path()), "ok") << "after kill " << kill;
  }
  std::printf(
      "crash safety: %d SIGKILLs survived, %ld acknowledged teaches all present, %ld "
      "calls in doubt (%ld committed whole, the rest absent), %zu instances at the end\n",
      kKills, acknowledged_total, in_doubt_total, recovered_in_doubt, known.size());
  EXPECT_GT(acknowledged_total, kKills);  // the kills did hit a daemon that was teaching
}

}  // namespace
}  // namespace affordance::testing
