// Kill -9 of a writer at random moments: every commit it acknowledged survives, nothing is half
// written, and the file passes integrity_check. (Atomicity, not power-loss durability: see the
// platform notes.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <set>
#include <thread>

#include "storage/knowledge_store.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::MakeInstance;
using testing::StorePlan;
using testing::TempDatabase;

// The child: commits forever, writing each acknowledged id to `ack_fd`. Each commit adds one
// instance and taught + 1 in the same transaction, and updates the previous instance's record.
[[noreturn]] void CommitForever(const std::string& path, int ack_fd, unsigned seed) {
  auto store = KnowledgeStore::Open(path);
  if (!store.ok()) ::_exit(2);
  auto state = (*store)->LoadLearnerState();
  if (!state.ok()) ::_exit(3);
  LearnerState learner = *state;
  core::InstanceId previous = 0;
  for (unsigned i = 0;; ++i) {
    core::TeachPlan plan = StorePlan(1, 1);
    if (previous != 0) plan.record_updates = {{previous, {learner.taught, learner.taught}}};
    LearnerState next = learner;
    next.taught += 1;
    next.class_counts[{"graspable"}] += 1;
    auto id = (*store)->CommitTeach(plan, MakeInstance(seed + i, {"graspable"}, 200), {}, next);
    if (!id.ok()) ::_exit(4);
    learner = next;
    previous = *id;
    const core::InstanceId acked = *id;
    if (::write(ack_fd, &acked, sizeof acked) != sizeof acked) ::_exit(5);
  }
}

TEST(KnowledgeStoreCrash, KilledWriterLosesNothingAcknowledged) {
  TempDatabase db;
  std::mt19937 rng(std::random_device{}());
  std::uniform_int_distribution<int> delay_ms(5, 300);
  std::set<core::InstanceId> acked;
  std::size_t unacknowledged = 0;  // committed, killed before the ack: allowed, not required
  constexpr int kRounds = 20;
  for (int round = 0; round < kRounds; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      CommitForever(db.path(), fds[1], static_cast<unsigned>(round) * 100000u);
    }
    ::close(fds[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int wstatus = 0;
    ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
    // Killed by us, not exited on an error of its own.
    ASSERT_TRUE(WIFSIGNALED(wstatus)) << "child exited with " << WEXITSTATUS(wstatus);
    core::InstanceId id;
    while (::read(fds[0], &id, sizeof id) == sizeof id) acked.insert(id);
    ::close(fds[0]);

    auto store = KnowledgeStore::Open(db.path());  // quick_check at open
    ASSERT_TRUE(store.ok()) << "round " << round << ": " << store.status().ToString();
    ASSERT_TRUE((*store)->IntegrityCheck().ok()) << "round " << round;
    auto all = (*store)->LoadAll();  // every blob passes its checksum
    ASSERT_TRUE(all.ok()) << all.status().ToString();
    std::set<core::InstanceId> present;
    for (const auto& s : *all) present.insert(s.instance.id);
    for (core::InstanceId a : acked) ASSERT_TRUE(present.count(a)) << "lost acked id " << a;
    // At most one commit past the last acknowledgement (committed, killed before the ack).
    ASSERT_LE(present.size(), acked.size() + static_cast<std::size_t>(round + 1));
    unacknowledged = present.size() - acked.size();
    auto state = (*store)->LoadLearnerState();
    ASSERT_TRUE(state.ok());
    EXPECT_EQ(state->taught, static_cast<int>(all->size())) << "state and instances diverged";
  }
  std::cout << "[ crash    ] " << kRounds << " kills, " << acked.size()
            << " acknowledged commits, all present; " << unacknowledged
            << " committed but killed before acknowledging\n";
}

}  // namespace
}  // namespace affordance::storage
