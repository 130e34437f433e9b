// A fleet: two real affordanced processes on one real PostgreSQL 15 server (started by the test,
// tests/storage/postgres_server.h; skipped when it is not installed). Teaching on one is answered
// by the other; a daemon killed mid-import loses nothing it acknowledged; with the server down
// Classify answers from memory and Teach is UNAVAILABLE; with it back both converge.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <set>
#include <thread>

#include "daemon_process.h"
#include "tests/storage/postgres_server.h"

namespace affordance::testing {
namespace {

using Clock = std::chrono::steady_clock;
using storage::testing::PostgresServer;

const char* kConfig = "log_level: info\nseed_manifest: ''\n";

std::unique_ptr<grpc::ClientContext> Context(int seconds = 60) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

std::string Sample(const std::string& name) { return ReadFile(SampleDir() + "/" + name); }

grpc::Status Teach(v1::Affordance::Stub& stub, const std::string& bytes, const std::string& label,
                   v1::TeachResponse* response) {
  v1::TeachRequest request;
  request.mutable_cloud()->set_file(bytes);
  request.add_labels(label);
  request.set_force_store(true);
  return stub.Teach(Context().get(), request, response);
}

v1::GetStatusResponse Status(v1::Affordance::Stub& stub) {
  v1::GetStatusResponse status;
  (void)stub.GetStatus(Context(5).get(), {}, &status);
  return status;
}

std::set<std::int64_t> Ids(v1::Affordance::Stub& stub) {
  std::set<std::int64_t> ids;
  v1::ListInstancesRequest request;
  request.set_page_size(1000);
  v1::ListInstancesResponse response;
  if (stub.ListInstances(Context(10).get(), request, &response).ok()) {
    for (const auto& i : response.instances()) ids.insert(i.id());
  }
  return ids;
}

// Polls `done` every 10 ms; the milliseconds it took, or -1 after `timeout`.
double MsUntil(const std::function<bool()>& done, std::chrono::seconds timeout) {
  const auto start = Clock::now();
  while (Clock::now() - start < timeout) {
    if (done()) return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

class FleetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why_not;
    server_ = PostgresServer::Shared(&why_not);
    if (server_ == nullptr) GTEST_SKIP() << "no PostgreSQL server: " << why_not;
    const std::string database = server_->CreateDatabase();
    ASSERT_FALSE(database.empty());
    uri_ = server_->Uri(database);
    for (auto* daemon : {&a_, &b_}) {
      *daemon = std::make_unique<Daemon>(daemon == &a_ ? dir_a_.path() : dir_b_.path(), kConfig);
      (*daemon)->set_store_path(uri_);
      (*daemon)->Start();
    }
    ASSERT_TRUE(a_->WaitServing()) << a_->log();
    ASSERT_TRUE(b_->WaitServing()) << b_->log();
  }

  PostgresServer* server_ = nullptr;
  std::string uri_;
  TempDir dir_a_, dir_b_;
  std::unique_ptr<Daemon> a_, b_;
};

TEST_F(FleetTest, TaughtOnOneIsAnsweredByTheOtherAndAKilledDaemonLosesNothing) {
  auto a = a_->Stub();
  auto b = b_->Stub();
  v1::TeachResponse taught;
  ASSERT_TRUE(Teach(*a, Sample("learn8_obj2.pcd"), "box", &taught).ok());
  const double seen_ms =
      MsUntil([&] { return Status(*b).instances() == 1; }, std::chrono::seconds(10));
  ASSERT_GE(seen_ms, 0) << "B never saw A's Teach\n" << b_->log();
  std::printf("[ fleet    ] a Teach on A answered by B after %.0f ms\n", seen_ms);
  v1::ClassifyRequest query;
  query.mutable_cloud()->set_file(Sample("learn9_obj1.pcd"));
  v1::ClassifyResponse answer;
  ASSERT_TRUE(b->Classify(Context().get(), query, &answer).ok());
  EXPECT_EQ(answer.labels(0).label(), "box");

  v1::ForgetRequest forget;
  forget.set_id(taught.id());
  v1::ForgetResponse forgotten;
  ASSERT_TRUE(b->Forget(Context().get(), forget, &forgotten).ok());
  EXPECT_GE(MsUntil([&] { return Status(*a).instances() == 0; }, std::chrono::seconds(10)), 0)
      << "A never saw B's Forget";

  // An import into A, killed (SIGKILL) after a few acknowledgements.
  const std::vector<std::string> files = {"learn8_obj2.pcd", "learn11_obj2.pcd", "learn38_obj2.pcd",
                                          "learn44_obj3.pcd"};
  std::mutex mutex;
  std::set<std::int64_t> acknowledged;
  std::atomic<bool> stop{false};
  std::thread import([&] {
    for (int i = 0; i < 200 && !stop; ++i) {
      v1::TeachResponse r;
      if (!Teach(*a, Sample(files[i % files.size()]), i % 2 ? "cylinder" : "box", &r).ok()) return;
      std::lock_guard lock(mutex);
      acknowledged.insert(r.id());
    }
  });
  EXPECT_GE(MsUntil(
                [&] {
                  std::lock_guard lock(mutex);
                  return acknowledged.size() >= 5;
                },
                std::chrono::seconds(60)),
            0);
  a_->Kill();
  stop = true;
  import.join();
  std::set<std::int64_t> acked;
  {
    std::lock_guard lock(mutex);
    acked = acknowledged;
  }
  ASSERT_GE(acked.size(), 5u);
  std::set<std::int64_t> on_b;
  EXPECT_GE(MsUntil(
                [&] {
                  on_b = Ids(*b);
                  return std::includes(on_b.begin(), on_b.end(), acked.begin(), acked.end());
                },
                std::chrono::seconds(10)),
            0)
      << acked.size() << " acknowledged, " << on_b.size() << " on B";
  EXPECT_EQ(b_->Health(), "SERVING");
  ASSERT_TRUE(b->Classify(Context().get(), query, &answer).ok()) << "B keeps serving";
}

TEST_F(FleetTest, WithTheServerDownClassifyAnswersAndTeachIsUnavailableThenBothConverge) {
  auto a = a_->Stub();
  auto b = b_->Stub();
  v1::TeachResponse taught;
  ASSERT_TRUE(Teach(*a, Sample("learn8_obj2.pcd"), "box", &taught).ok());
  ASSERT_TRUE(Teach(*a, Sample("learn38_obj2.pcd"), "cylinder", &taught).ok());
  ASSERT_GE(MsUntil([&] { return Status(*b).instances() == 2; }, std::chrono::seconds(10)), 0);

  ASSERT_TRUE(server_->Stop());
  v1::ClassifyRequest query;
  query.mutable_cloud()->set_file(Sample("learn9_obj1.pcd"));
  v1::ClassifyResponse answer;
  const grpc::Status classified = b->Classify(Context().get(), query, &answer);
  ASSERT_TRUE(classified.ok()) << classified.error_message();
  EXPECT_EQ(answer.labels(0).label(), "box") << "answered from memory";
  const grpc::Status refused = Teach(*b, Sample("learn11_obj2.pcd"), "box", &taught);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE) << refused.error_message();
  EXPECT_GE(MsUntil([&] { return !Status(*b).store_error().empty(); }, std::chrono::seconds(15)), 0)
      << "status reports the degraded store";
  EXPECT_EQ(b_->Health(), "SERVING") << "classification still works";

  ASSERT_TRUE(server_->Start());
  grpc::Status again;
  EXPECT_GE(MsUntil(
                [&] {
                  again = Teach(*b, Sample("learn11_obj2.pcd"), "box", &taught);
                  return again.ok();
                },
                std::chrono::seconds(30)),
            0)
      << "teaching never worked again: " << again.error_message();
  EXPECT_GE(MsUntil(
                [&] {
                  return Status(*a).instances() == 3 && Status(*b).instances() == 3 &&
                         Ids(*a) == Ids(*b);
                },
                std::chrono::seconds(30)),
            0)
      << "A " << Status(*a).instances() << ", B " << Status(*b).instances();
  EXPECT_TRUE(Status(*a).store_error().empty());
  EXPECT_TRUE(Status(*b).store_error().empty());
}

}  // namespace
}  // namespace affordance::testing
