#pragma once
// The fleet backend: a knowledge base on a PostgreSQL server, shared by any number of daemons.
// Connections come from a bounded pool (StoreOptions::max_connections), each with a statement
// timeout; sslmode and every other connection parameter come from the libpq URI, credentials
// from the URI or libpq's own sources (PGPASSFILE, ~/.pgpass, PGPASSWORD). Commits serialise on
// one row (the change head), take the next change sequence and NOTIFY it on the channel
// `affordance_changes`; WaitForChange LISTENs on its own connection.
#include <memory>
#include <string>

#include "storage/knowledge_store.h"

namespace affordance::storage {

class PostgresStore final : public KnowledgeStore {
 public:
  // See KnowledgeStore::Open. NotFound when the database holds no knowledge base and
  // options.create_if_missing is false.
  static core::StatusOr<std::unique_ptr<PostgresStore>> Open(const std::string& uri,
                                                             const StoreOptions& options);
  ~PostgresStore() override;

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
  const std::string& locator() const override { return shown_; }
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
  PostgresStore() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string shown_;  // the redacted URI
};

}  // namespace affordance::storage
