// The hostile soak: the real daemon (shipped defaults, descriptor limit 1024) on loopback, for a
// bounded time, against 16 clients that mix good Teach/Classify/Forget calls with oversized,
// malformed and compressed-bomb uploads, plus floods of idle connections. It checks that health
// answers every probe, that the daemon's peak RSS stays under a bound, and that nothing
// acknowledged is lost (every acknowledged Teach not forgotten is listed at the end and after a
// restart). Prints a table and one JSON line; exit 0 when every check holds.
//
//   affordance_soak [--seconds N] [--rss-bound-mb M] [--probe-deadline-s S]   (scripts/soak)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "grpc/health/v1/health.grpc.pb.h"
#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

using Clock = std::chrono::steady_clock;

struct Tally {
  std::mutex mutex;
  std::map<std::string, long> calls;  // kind/code -> count
  std::set<std::int64_t> acknowledged;
  std::set<std::int64_t> forgotten;
  void Count(const std::string& kind, const grpc::Status& s) {
    std::lock_guard lock(mutex);
    ++calls[kind + "/" + std::to_string(s.error_code())];
  }
};

int Run(int seconds, long rss_bound_mb, int probe_deadline_s) {
  rlimit own{};
  getrlimit(RLIMIT_NOFILE, &own);
  own.rlim_cur = own.rlim_max;
  setrlimit(RLIMIT_NOFILE, &own);
  TempDir dir;
  Daemon daemon(dir.path(), "seed_manifest: " + SampleDir() +
                                "/manifest.csv\nmetrics: {listen: ''}\nlog_level: error\n");
  daemon.set_command_prefix({"prlimit", "--nofile=1024:1024"});
  daemon.Start();
  if (!daemon.WaitServing()) {
    std::fprintf(stderr, "soak: the daemon did not start\n%s\n", daemon.log().c_str());
    return 1;
  }
  const int port = PortOf(daemon.address());
  const auto clouds = SampleClouds();
  const std::string bomb = CompressedBombPcd();
  const std::string oversized(70u << 20, 'x');  // beyond the 64 MiB upload limit
  Tally tally;
  std::atomic<bool> stop{false};
  const auto end = Clock::now() + std::chrono::seconds(seconds);

  std::vector<std::thread> threads;
  for (int c = 0; c < 16; ++c) {
    threads.emplace_back([&, c] {
      std::mt19937 random(static_cast<unsigned>(c) * 7919u + 1u);
      auto stub = daemon.Stub();
      while (!stop) {
        const int kind = static_cast<int>(random() % 10);
        const std::string& cloud = clouds[random() % clouds.size()];
        if (kind < 4) {  // good Classify
          v1::ClassifyRequest r;
          r.mutable_cloud()->set_file(cloud);
          v1::ClassifyResponse a;
          tally.Count("classify", stub->Classify(Deadline(30).get(), r, &a));
        } else if (kind < 6) {  // good Teach, sometimes Forget it again
          v1::TeachResponse a;
          const grpc::Status s = TeachBytes(*stub, cloud, kind == 4 ? "box" : "cylinder", &a);
          tally.Count("teach", s);
          if (s.ok() && a.stored()) {
            std::lock_guard lock(tally.mutex);
            tally.acknowledged.insert(a.id());
          }
          if (s.ok() && a.stored() && random() % 2 == 0) {
            v1::ForgetRequest f;
            f.set_id(a.id());
            v1::ForgetResponse fa;
            const grpc::Status fs = stub->Forget(Deadline(30).get(), f, &fa);
            tally.Count("forget", fs);
            if (fs.ok()) {
              std::lock_guard lock(tally.mutex);
              tally.forgotten.insert(a.id());
            }
          }
        } else if (kind == 6) {  // malformed
          v1::ClassifyRequest r;
          r.mutable_cloud()->set_file("# .PCD v0.7\nFIELDS x y z\nPOINTS banana\n");
          v1::ClassifyResponse a;
          tally.Count("malformed", stub->Classify(Deadline(30).get(), r, &a));
        } else if (kind == 7) {  // compressed bomb
          v1::ClassifyRequest r;
          r.mutable_cloud()->set_file(bomb);
          v1::ClassifyResponse a;
          tally.Count("bomb", stub->Classify(Deadline(30).get(), r, &a));
        } else if (kind == 8 && random() % 8 == 0) {  // oversized (rarely: 70 MB each)
          v1::ClassifyRequest r;
          r.mutable_cloud()->set_file(oversized);
          v1::ClassifyResponse a;
          tally.Count("oversized", stub->Classify(Deadline(30).get(), r, &a));
        } else {  // an idle-connection flood of 300 sockets held for a second
          std::vector<int> flood;
          for (int i = 0; i < 300; ++i) {
            const int fd = ConnectRaw(port);
            if (fd >= 0) flood.push_back(fd);
          }
          std::this_thread::sleep_for(std::chrono::seconds(1));
          for (int fd : flood) close(fd);
          std::lock_guard lock(tally.mutex);
          tally.calls["flood/connections"] += static_cast<long>(flood.size());
        }
      }
    });
  }
  long probes = 0, answered = 0;
  long peak_kb = 0;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ++probes;
    const std::string health = FreshHealth(daemon.address(), probe_deadline_s);
    answered += health == "SERVING";
    if (health != "SERVING") {
      std::lock_guard lock(tally.mutex);
      ++tally.calls["health/" + health];
    }
    peak_kb = std::max(peak_kb, PeakRssKb(daemon.pid()));
  }
  stop = true;
  for (auto& t : threads) t.join();

  // Nothing acknowledged is lost: listed now, and after a restart.
  std::set<std::int64_t> expected;
  std::set_difference(tally.acknowledged.begin(), tally.acknowledged.end(), tally.forgotten.begin(),
                      tally.forgotten.end(), std::inserter(expected, expected.end()));
  auto missing_from = [&](const std::vector<std::int64_t>& listed) {
    const std::set<std::int64_t> have(listed.begin(), listed.end());
    long missing = 0;
    for (std::int64_t id : expected) missing += have.count(id) == 0;
    return missing;
  };
  grpc::Status listed_status;
  const long missing_live = missing_from(ListIds(*daemon.Stub(), &listed_status));
  daemon.Signal(SIGTERM);
  const int exit_code = daemon.WaitExit(std::chrono::seconds(30));
  daemon.set_command_prefix({});
  daemon.Start();
  long missing_restart = static_cast<long>(expected.size());
  if (daemon.WaitServing()) missing_restart = missing_from(ListIds(*daemon.Stub(), &listed_status));

  const std::string title = "soak (" + std::to_string(seconds) + " s, 16 clients)";
  std::printf("%-28s %12s\n", title.c_str(), "count");
  for (const auto& [key, count] : tally.calls) std::printf("%-28s %12ld\n", key.c_str(), count);
  std::printf("%-28s %7ld/%-4ld\n", "health answered", answered, probes);
  std::printf("%-28s %12ld\n", "peak RSS (MB)", peak_kb / 1024);
  std::printf("%-28s %12zu\n", "acknowledged, not forgotten", expected.size());
  std::printf("%-28s %12ld\n", "missing (live)", missing_live);
  std::printf("%-28s %12ld\n", "missing (after restart)", missing_restart);
  std::printf(
      "{\"seconds\": %d, \"health_probes\": %ld, \"health_answered\": %ld, "
      "\"peak_rss_mb\": %ld, \"rss_bound_mb\": %ld, \"acknowledged\": %zu, "
      "\"missing_live\": %ld, \"missing_after_restart\": %ld, \"sigterm_exit\": %d}\n",
      seconds, probes, answered, peak_kb / 1024, rss_bound_mb, expected.size(), missing_live,
      missing_restart, exit_code);
  const bool pass = answered == probes && peak_kb / 1024 <= rss_bound_mb && missing_live == 0 &&
                    missing_restart == 0 && exit_code == 0;
  std::printf("soak: %s\n", pass ? "PASS" : "FAIL");
  if (!pass) std::fprintf(stderr, "%s\n", daemon.log().substr(0, 4000).c_str());
  return pass ? 0 : 1;
}

}  // namespace
}  // namespace affordance::testing

int main(int argc, char** argv) {
  int seconds = 300;
  long rss_bound_mb = 1024;
  int probe_deadline_s = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::max(5, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--rss-bound-mb") == 0) rss_bound_mb = std::atol(argv[i + 1]);
    if (std::strcmp(argv[i], "--probe-deadline-s") == 0) {
      probe_deadline_s = std::max(1, std::atoi(argv[i + 1]));
    }
  }
  return affordance::testing::Run(seconds, rss_bound_mb, probe_deadline_s);
}
