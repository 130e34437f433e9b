#pragma once
// The embedded backend: one SQLite file (WAL, synchronous=FULL, busy timeout, BEGIN IMMEDIATE
// writes, migrations by PRAGMA user_version; storage/schema.h). Backup may run concurrently
// with writes (it uses its own connection); every other method takes an internal mutex around
// the store's single connection, so concurrent calls are safe but do not run in parallel.
#include <memory>
#include <string>

#include "storage/knowledge_store.h"

namespace affordance::storage {

class SqliteStore final : public KnowledgeStore {
 public:
  // See KnowledgeStore::Open.
  static core::StatusOr<std::unique_ptr<SqliteStore>> Open(const std::string& path,
                                                           const StoreOptions& options);
  ~SqliteStore() override;

  core::StatusOr<std::vector<StoredInstance>> LoadAll() const override;
  core::StatusOr<LearnerState> LoadLearnerState() const override;
  core::StatusOr<core::InstanceId> CommitTeach(const core::TeachPlan& plan,
                                               const core::Instance& candidate,
                                               const InstanceMetadata& metadata,
                                               const LearnerState& state) override;
  core::Status SetMarker(const std::string& key, const std::string& value) override;
  core::StatusOr<std::string> GetMarker(const std::string& key) const override;
  core::StatusOr<int> Remove(const std::vector<core::InstanceId>& ids) override;
  core::StatusOr<std::optional<StoredInstance>> Get(core::InstanceId id) const override;
  core::StatusOr<std::vector<core::InstanceId>> ListIds(const ListQuery& query) const override;
  core::StatusOr<std::int64_t> Count() const override;
  core::StatusOr<std::map<std::string, int>> CountByLabel() const override;
  core::Status IntegrityCheck() const override;
  core::Status Backup(const std::string& destination_path) const override;
  const std::string& locator() const override { return path_; }
  std::int64_t SizeBytes() const override;
  core::StatusOr<ChangeBatch> ChangesSince(std::int64_t seq) const override;
  core::StatusOr<bool> WaitForChange(std::int64_t seq, int timeout_ms) const override;
  core::StatusOr<StoreSnapshot> Export() const override;
  core::Status Import(const StoreSnapshot& snapshot) override;
  core::StatusOr<std::vector<StoredInstance>> LoadAllWithoutClouds() const override;
  core::StatusOr<std::vector<std::pair<core::InstanceId, core::Points>>> LoadClouds(
      core::InstanceId after_id, int limit) const override;
  std::vector<std::int64_t> TakeOwnCommits() override;
  core::StatusOr<std::int64_t> PruneChanges() override;
  core::Status PutTaughtCloud(core::InstanceId id, std::string_view bytes) override;
  core::StatusOr<std::optional<std::string>> GetTaughtCloud(core::InstanceId id) const override;

 private:
  SqliteStore() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace affordance::storage
