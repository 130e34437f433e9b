// Graceful shutdown under load: SIGTERM while Classify and Teach calls are in flight -> exit 0
// within the grace period; every acknowledged Teach is served by the restarted daemon; calls
// that did not finish were refused cleanly (UNAVAILABLE), never answered wrongly.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

using Clock = std::chrono::steady_clock;

TEST(GracefulShutdown, SigtermUnderLoadExitsZeroAndKeepsTheKnowledgeBase) {
  constexpr int kGraceS = 5;
  TempDir dir;
  Daemon daemon(dir.path(), "seed_manifest: " + SampleDir() + "/manifest.csv\n" +
                                "metrics: {listen: ''}\nserver_threads: 24\n" +
                                "limits: {max_concurrent_requests: 16, shutdown_grace_s: " +
                                std::to_string(kGraceS) + "}\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto clouds = SampleClouds();
  auto stub = daemon.Stub();
  grpc::Status listed;
  const auto seeded = ListIds(*stub, &listed);
  ASSERT_TRUE(listed.ok());

  std::mutex mutex;
  std::set<std::int64_t> acked(seeded.begin(), seeded.end());
  std::map<grpc::StatusCode, int> codes;
  std::atomic<int> in_flight_at_stop{0}, failed_teaches{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      auto s = daemon.Stub();
      for (std::size_t n = c; !stop; n += 8) {
        grpc::Status status;
        if (c % 2 == 0) {
          v1::TeachResponse taught;
          status = TeachBytes(*s, clouds[n % clouds.size()], "shutdown", &taught);
          if (status.ok()) {
            std::lock_guard lock(mutex);
            acked.insert(taught.id());
          } else {
            ++failed_teaches;
          }
        } else {
          v1::ClassifyRequest request;
          request.mutable_cloud()->set_file(clouds[n % clouds.size()]);
          v1::ClassifyResponse response;
          status = s->Classify(Deadline().get(), request, &response);
          // An answer without labels is no answer: counted apart (DATA_LOSS), never allowed.
          if (status.ok() && response.labels_size() == 0)
            status = grpc::Status(grpc::StatusCode::DATA_LOSS, "OK without labels");
        }
        std::lock_guard lock(mutex);
        ++codes[status.error_code()];
        if (!status.ok()) return;  // the daemon is going away
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto sigterm = Clock::now();
  daemon.Signal(SIGTERM);
  const int exit_code = daemon.WaitExit(std::chrono::seconds(kGraceS + 10));
  const double stop_s = std::chrono::duration<double>(Clock::now() - sigterm).count();
  stop = true;
  for (auto& t : clients) t.join();
  EXPECT_EQ(exit_code, 0) << daemon.log();
  EXPECT_LT(stop_s, kGraceS + 5.0) << "shutdown took longer than the grace period allows";
  std::printf(
      "graceful shutdown: exit %d after %.2f s; calls OK %d, UNAVAILABLE %d, CANCELLED %d\n",
      exit_code, stop_s, codes[grpc::StatusCode::OK], codes[grpc::StatusCode::UNAVAILABLE],
      codes[grpc::StatusCode::CANCELLED]);
  // A call gRPC had received but not yet handed to a handler when the server shut down ends
  // CANCELLED (gRPC's own semantics); a client stops at its first failed call, so that can
  // happen at most once per client.
  for (const auto& [code, count] : codes) {
    EXPECT_TRUE(code == grpc::StatusCode::OK || code == grpc::StatusCode::UNAVAILABLE ||
                code == grpc::StatusCode::CANCELLED)
        << count << " calls ended with code " << code;
  }
  EXPECT_LE(codes[grpc::StatusCode::CANCELLED], static_cast<int>(clients.size()));
  EXPECT_GT(codes[grpc::StatusCode::OK], 0);

  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  stub = daemon.Stub();
  const auto ids = ListIds(*stub, &listed);
  ASSERT_TRUE(listed.ok());
  const std::set<std::int64_t> present(ids.begin(), ids.end());
  for (std::int64_t id : acked) EXPECT_TRUE(present.count(id)) << "lost acknowledged id " << id;
  // Anything else present was a Teach whose reply the shutdown cut off.
  EXPECT_LE(present.size(), acked.size() + static_cast<std::size_t>(failed_teaches.load()));
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

}  // namespace
}  // namespace affordance::testing
