// Load: 16 concurrent clients mix Classify with Teach+Forget cycles for AFFORDANCE_LOAD_SECONDS
// (default 20). No call fails except the deliberate ones (Forget of an unknown id); p50/p99 per
// method are printed; the daemon's RSS after warm-up stays flat across the teach/forget cycles
// (not asserted under AddressSanitizer: its quarantine and shadow memory grow with every
// allocation by design; LeakSanitizer at the daemon's exit checks for leaks there instead).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

using Clock = std::chrono::steady_clock;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

TEST(Load, SixteenClientsNoFailuresFlatMemory) {
  constexpr int kClients = 16;
  const char* env = std::getenv("AFFORDANCE_LOAD_SECONDS");
  const int seconds = env ? std::max(8, std::atoi(env)) : 20;
  TempDir dir;
  // Room for every client: admission must not refuse anyone in this test.
  Daemon daemon(dir.path(), "seed_manifest: " + SampleDir() +
                                "/manifest.csv\n"
                                "metrics: {listen: ''}\nserver_threads: 40\nlog_level: warn\n"
                                "limits: {max_concurrent_requests: 32}\n"
                                "pipeline: {preprocess: {voxel_leaf_m: 0.02}}\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto clouds = SampleClouds();
  ASSERT_FALSE(clouds.empty());
  auto stub = daemon.Stub();
  v1::GetStatusResponse before;
  ASSERT_TRUE(stub->GetStatus(Deadline().get(), {}, &before).ok());

  std::mutex mutex;
  std::map<std::string, std::vector<double>> latency_ms;
  std::map<std::string, int> failures;  // unexpected only
  std::atomic<long> deliberate{0}, calls{0};
  std::atomic<bool> stop{false};
  auto timed = [&](const std::string& method, auto call) {
    const auto start = Clock::now();
    const grpc::Status status = call();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    ++calls;
    std::lock_guard lock(mutex);
    latency_ms[method].push_back(ms);
    return status;
  };
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      auto s = daemon.Stub();
      for (std::size_t n = 0; !stop; ++n) {
        const std::string& cloud = clouds[(n + c) % clouds.size()];
        if ((n + c) % 3 != 0) {
          v1::ClassifyRequest request;
          request.mutable_cloud()->set_file(cloud);
          v1::ClassifyResponse response;
          const auto status =
              timed("Classify", [&] { return s->Classify(Deadline().get(), request, &response); });
          if (!status.ok()) {
            std::lock_guard lock(mutex);
            ++failures["Classify " + std::to_string(status.error_code())];
          }
          continue;
        }
        v1::TeachResponse taught;
        const auto status = timed("Teach", [&] { return TeachBytes(*s, cloud, "load", &taught); });
        if (!status.ok()) {
          std::lock_guard lock(mutex);
          ++failures["Teach " + std::to_string(status.error_code())];
          continue;
        }
        v1::ForgetRequest forget;
        forget.set_id(taught.id());
        v1::ForgetResponse forgotten;
        auto forgot =
            timed("Forget", [&] { return s->Forget(Deadline().get(), forget, &forgotten); });
        if (!forgot.ok()) {
          std::lock_guard lock(mutex);
          ++failures["Forget " + std::to_string(forgot.error_code())];
        }
        // Deliberate: forgetting it again is NOT_FOUND, and nothing else.
        forgot = timed("Forget", [&] { return s->Forget(Deadline().get(), forget, &forgotten); });
        if (forgot.error_code() == grpc::StatusCode::NOT_FOUND) {
          ++deliberate;
        } else {
          std::lock_guard lock(mutex);
          ++failures["second Forget " + std::to_string(forgot.error_code())];
        }
      }
    });
  }
  // RSS after a quarter of the run (warm-up: allocator pools, gRPC threads), then at the end.
  std::this_thread::sleep_for(std::chrono::seconds(seconds) / 4);
  const long warm_kb = daemon.RssKb();
  long peak_kb = warm_kb;
  const auto end = Clock::now() + std::chrono::seconds(seconds) * 3 / 4;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    peak_kb = std::max(peak_kb, daemon.RssKb());
  }
  const long end_kb = daemon.RssKb();
  stop = true;
  for (auto& t : clients) t.join();

  std::printf("load: %d clients, %d s, %ld calls, %ld deliberate NOT_FOUND\n", kClients, seconds,
              calls.load(), deliberate.load());
  for (const auto& [method, ms] : latency_ms) {
    std::printf("  %-8s n=%zu p50=%.1f ms p99=%.1f ms max=%.1f ms\n", method.c_str(), ms.size(),
                Percentile(ms, 0.5), Percentile(ms, 0.99), Percentile(ms, 1.0));
  }
  std::printf("  RSS after warm-up %ld KiB, at the end %ld KiB (peak %ld KiB, %+.1f%%)\n", warm_kb,
              end_kb, peak_kb, 100.0 * (end_kb - warm_kb) / warm_kb);
  for (const auto& [what, count] : failures) ADD_FAILURE() << count << " x " << what;
  EXPECT_GT(latency_ms["Teach"].size(), 0u);
  EXPECT_GT(latency_ms["Classify"].size(), 0u);
  ASSERT_GT(warm_kb, 0);
  if (kAddressSanitizer) {
    std::printf("  (RSS growth not asserted: AddressSanitizer build)\n");
  } else {
    EXPECT_LT(end_kb, warm_kb * 12 / 10) << "RSS grew more than 20% across teach/forget cycles";
  }

  // Every Teach was forgotten: the knowledge base is as it was.
  v1::GetStatusResponse after;
  ASSERT_TRUE(stub->GetStatus(Deadline().get(), {}, &after).ok());
  EXPECT_EQ(after.instances(), before.instances());
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

}  // namespace
}  // namespace affordance::testing
