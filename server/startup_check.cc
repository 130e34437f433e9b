#include "server/startup_check.h"

#include <unistd.h>

#include <filesystem>

#include "config/config_loader.h"
#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "server/auth.h"
#include "server/tls_credentials.h"
#include "storage/postgres_locator.h"

namespace affordance::server {
namespace {

core::Status WithKey(const std::string& key, const core::Status& status) {
  if (status.ok()) return status;
  return core::Status(status.code(), key + ": " + status.message());
}

// The store is opened read-write and created when missing: the file, or else its directory,
// must be writable.
core::Status CheckStoreLocation(const std::string& path) {
  namespace fs = std::filesystem;
  if (storage::IsPostgresLocator(path)) return core::Status::Ok();  // reached when opened
  std::error_code error;
  if (fs::exists(path, error)) {
    if (fs::is_directory(path, error)) return core::InvalidArgument(path + " is a directory");
    if (access(path.c_str(), R_OK | W_OK) != 0) {
      return core::FailedPrecondition(path + " is not readable and writable by this user");
    }
    return core::Status::Ok();
  }
  fs::path directory = fs::path(path).parent_path();
  if (directory.empty()) directory = ".";
  if (!fs::is_directory(directory, error)) {
    return core::NotFound("directory " + directory.string() + " does not exist (create it)");
  }
  if (access(directory.c_str(), W_OK) != 0) {
    return core::FailedPrecondition("directory " + directory.string() +
                                    " is not writable by this user");
  }
  return core::Status::Ok();
}

core::Status CheckSeedManifest(const DaemonConfig& config) {
  if (config.seed_manifest.empty()) return core::Status::Ok();
  AFF_ASSIGN_OR_RETURN(const std::vector<config::ManifestEntry> entries,
                       config::ReadManifestFile(config.seed_manifest));
  core::ReadLimits limits;
  limits.max_points = config.limits.max_points;
  limits.max_bytes = config.limits.max_cloud_bytes;
  for (const config::ManifestEntry& entry : entries) {
    auto cloud = core::ReadCloudFile(entry.file, limits);
    if (!cloud.ok()) {
      return core::Status(cloud.status().code(), config.seed_manifest + " line " +
                                                     std::to_string(entry.line) + ": " +
                                                     entry.file + ": " + cloud.status().message());
    }
  }
  return core::Status::Ok();
}

}  // namespace

core::Status CheckStartup(const DaemonConfig& config, const char* credentials_dir) {
  AFF_RETURN_IF_ERROR(config::ValidateDaemonConfig(config));
  auto tokens = LoadTokens(config.security, credentials_dir);
  if (!tokens.ok()) return WithKey("security", tokens.status());
  auto credentials = MakeServerCredentials(config.security);
  if (!credentials.ok()) return WithKey("security", credentials.status());
  AFF_RETURN_IF_ERROR(WithKey("store", CheckStoreLocation(config.store_path)));
  return WithKey("seed_manifest", CheckSeedManifest(config));
}

}  // namespace affordance::server
