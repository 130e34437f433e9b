#include "admin/verify.h"

#include "storage/knowledge_store.h"

namespace affordance::admin {

core::StatusOr<VerifyReport> VerifyStore(const std::string& store_path) {
  storage::StoreOptions options;
  options.read_only = true;
  options.create_if_missing = false;
  options.quick_check_on_open = false;  // the full check follows
  AFF_ASSIGN_OR_RETURN(const auto store, storage::KnowledgeStore::Open(store_path, options));
  AFF_RETURN_IF_ERROR(store->IntegrityCheck());
  AFF_ASSIGN_OR_RETURN(const std::vector<storage::StoredInstance> instances, store->LoadAll());
  AFF_RETURN_IF_ERROR(store->LoadLearnerState().status());  // decodes, or names what is wrong
  VerifyReport report;
  report.schema_version = storage::KnowledgeStore::SchemaVersion();
  report.instances = static_cast<std::int64_t>(instances.size());
  for (const storage::StoredInstance& s : instances) {
    for (const std::string& label : s.instance.labels) ++report.labels[label];
  }
  return report;
}

}  // namespace affordance::admin
