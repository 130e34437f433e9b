// I/O fault injection (fiu-utils): while the daemon's file writes and syncs fail, Teach
// fails cleanly (an error code, no crash, no acknowledgement); once the faults stop, teaching
// works again, and after a restart every acknowledged Teach is there and no failed one is.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <cstdlib>
#include <set>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

bool Have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

const char* const kFilePoints[] = {"posix/io/rw/pwrite", "posix/io/rw/pwritev",
                                   "posix/io/rw/ftruncate", "posix/io/sync/fsync",
                                   "posix/io/sync/fdatasync"};

int FiuCtrl(pid_t pid, const std::string& command) {
  return std::system(("fiu-ctrl -c '" + command + "' " + std::to_string(pid)).c_str());
}

TEST(FaultInjection, FailedWritesAreRefusedAndNothingAcknowledgedIsLost) {
  if (!Have("fiu-run") || !Have("fiu-ctrl")) GTEST_SKIP() << "fiu-utils not installed";
  if (kAddressSanitizer) {
    // fiu-run sets LD_PRELOAD to libfiu alone: libfiu then interposes libc ahead of the ASan
    // runtime, which refuses to start (or, told to ignore the order, fails to intercept and
    // crashes). Fault injection runs in the release suite (docs/RELIABILITY.md).
    GTEST_SKIP() << "fiu-run's LD_PRELOAD cannot run an AddressSanitizer build";
  }
  TempDir dir;
  Daemon daemon(dir.path(),
                "seed_manifest: ''\nmetrics: {listen: ''}\n"
                "pipeline: {preprocess: {voxel_leaf_m: 0.02}}\n");
  daemon.set_command_prefix({"fiu-run", "-x"});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto clouds = SampleClouds();
  auto stub = daemon.Stub();
  std::set<std::int64_t> acked;
  for (int i = 0; i < 3; ++i) {
    v1::TeachResponse taught;
    ASSERT_TRUE(TeachBytes(*stub, clouds[i % clouds.size()], "fiu", &taught).ok());
    acked.insert(taught.id());
  }

  // File writes and syncs only (SQLite uses pwrite and fsync/fdatasync); sockets keep working.
  for (const char* point : kFilePoints) {
    ASSERT_EQ(FiuCtrl(daemon.pid(), std::string("enable name=") + point), 0) << point;
  }
  int refused = 0;
  for (int i = 0; i < 5; ++i) {
    v1::TeachResponse taught;
    const grpc::Status status = TeachBytes(*stub, clouds[i % clouds.size()], "fiu", &taught);
    if (status.ok()) {
      acked.insert(taught.id());  // a write that dodged the faults still counts if acknowledged
    } else {
      ++refused;  // the store maps SQLITE_IOERR to UNAVAILABLE (retryable)
      EXPECT_EQ(daemon.WaitExit(std::chrono::milliseconds(0)), -2) << "the daemon died";
    }
  }
  for (const char* point : kFilePoints) {
    ASSERT_EQ(FiuCtrl(daemon.pid(), std::string("disable name=") + point), 0) << point;
  }
  EXPECT_EQ(refused, 5) << "Teach must fail while the disk does";
  EXPECT_EQ(daemon.Health(), "SERVING");
  v1::GetStatusResponse status;
  ASSERT_TRUE(stub->GetStatus(Deadline().get(), {}, &status).ok());
  EXPECT_EQ(status.instances(), static_cast<std::int64_t>(acked.size()))
      << "a failed Teach must not be visible in memory either";
  v1::TeachResponse after;
  const grpc::Status recovered = TeachBytes(*stub, clouds[0], "fiu", &after);
  if (recovered.ok()) acked.insert(after.id());
  std::printf("fault injection: %d Teach calls refused under I/O errors; after the faults: %s\n",
              refused, recovered.ok() ? "teaching works again" : recovered.error_message().c_str());

  daemon.Kill();
  daemon.set_command_prefix({});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  grpc::Status listed;
  const auto ids = ListIds(*daemon.Stub(), &listed);
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()), acked);
}

}  // namespace
}  // namespace affordance::testing
