#include "admin/migrate.h"

#include <optional>

#include "storage/knowledge_store.h"
#include "storage/representation_codec.h"
#include "storage/stored_instance.h"

namespace affordance::admin {
namespace {

core::Status Differs(const std::string& what) {
  return core::DataLoss("the copy differs from the source: " + what);
}

// The copy holds exactly the source's instances, markers and learner state.
core::Status CompareCopies(const storage::StoreSnapshot& source,
                           const storage::StoreSnapshot& copy) {
  if (copy.instances.size() != source.instances.size()) {
    return Differs(std::to_string(copy.instances.size()) + " instances instead of " +
                   std::to_string(source.instances.size()));
  }
  for (std::size_t i = 0; i < source.instances.size(); ++i) {
    const core::InstanceId id = source.instances[i].instance.id;
    if (copy.instances[i].instance.id != id) {
      return Differs("instance " + std::to_string(id) + " is missing");
    }
    if (storage::InstanceChecksum(copy.instances[i]) !=
        storage::InstanceChecksum(source.instances[i])) {
      return Differs("instance " + std::to_string(id) + " fails its checksum");
    }
  }
  if (copy.markers != source.markers) return Differs("the markers");
  if (storage::EncodeLearnerState(copy.state) != storage::EncodeLearnerState(source.state)) {
    return Differs("the learner state");
  }
  return core::Status::Ok();
}

// Copies the taught cloud of every instance that has one, reading each copy back; returns how
// many were copied.
core::StatusOr<std::int64_t> CopyTaughtClouds(const storage::KnowledgeStore& source,
                                              storage::KnowledgeStore& target,
                                              const storage::StoreSnapshot& snapshot) {
  std::int64_t copied = 0;
  for (const storage::StoredInstance& stored : snapshot.instances) {
    const core::InstanceId id = stored.instance.id;
    AFF_ASSIGN_OR_RETURN(const std::optional<std::string> cloud, source.GetTaughtCloud(id));
    if (!cloud) continue;
    AFF_RETURN_IF_ERROR(target.PutTaughtCloud(id, *cloud));
    AFF_ASSIGN_OR_RETURN(const std::optional<std::string> copy, target.GetTaughtCloud(id));
    if (copy != cloud) return Differs("the taught cloud of instance " + std::to_string(id));
    ++copied;
  }
  return copied;
}

}  // namespace

core::StatusOr<MigrateReport> MigrateStore(const std::string& from, const std::string& to) {
  storage::StoreOptions reading;
  reading.read_only = true;
  reading.create_if_missing = false;
  AFF_ASSIGN_OR_RETURN(const auto source, storage::KnowledgeStore::Open(from, reading));
  storage::StoreOptions writing;
  writing.exclusive = true;  // no daemon may write the target meanwhile (SQLite)
  AFF_ASSIGN_OR_RETURN(const auto target, storage::KnowledgeStore::Open(to, writing));

  AFF_ASSIGN_OR_RETURN(const storage::StoreSnapshot snapshot, source->Export());
  AFF_RETURN_IF_ERROR(target->Import(snapshot));
  AFF_ASSIGN_OR_RETURN(const storage::StoreSnapshot copy, target->Export());
  AFF_RETURN_IF_ERROR(CompareCopies(snapshot, copy));
  AFF_ASSIGN_OR_RETURN(const std::int64_t taught_clouds,
                       CopyTaughtClouds(*source, *target, snapshot));
  AFF_ASSIGN_OR_RETURN(const std::int64_t count, target->Count());
  if (count != static_cast<std::int64_t>(snapshot.instances.size())) {
    return Differs("the target counts " + std::to_string(count) + " instances");
  }
  MigrateReport report;
  report.instances = count;
  report.markers = snapshot.markers.size();
  report.taught_clouds = taught_clouds;
  report.from = source->locator();
  report.to = target->locator();
  return report;
}

}  // namespace affordance::admin
