// forget, list, show, status, health, export, backup.
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/commands.h"
#include "client/iso_time.h"
#include "core/io/cloud_reader.h"
#include "core/util/printable.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace affordance::client {
namespace {

using nlohmann::json;

std::string JoinLabels(const google::protobuf::RepeatedPtrField<std::string>& labels) {
  std::string joined;
  for (const auto& l : labels) joined += (joined.empty() ? "" : ";") + core::Printable(l, 64);
  return joined;
}

json SummaryJson(const v1::InstanceSummary& s) {
  return {{"id", s.id()},
          {"labels", std::vector<std::string>(s.labels().begin(), s.labels().end())},
          {"name", s.name()},
          {"source", s.source()},
          {"note", s.note()},
          {"content_sha256", s.content_sha256()},
          {"created", IsoTime(s.created_unix_ms())},
          {"created_unix_ms", s.created_unix_ms()},
          {"primitive_count", s.primitives()},
          {"point_count", s.points()},
          {"attempts", s.attempts()},
          {"successes", s.successes()}};
}

// Fetches one page, or all of them; stops at the first error.
core::Status FetchInstances(v1::Affordance::Stub& stub, const GlobalOptions& global,
                            const std::string& label, bool all, int page_size,
                            std::vector<v1::InstanceSummary>* out, std::int64_t* total) {
  std::string token;
  do {
    v1::ListInstancesRequest request;
    request.set_label(label);
    request.set_page_size(page_size);
    request.set_page_token(token);
    v1::ListInstancesResponse response;
    auto context = MakeContext(global);
    AFF_RETURN_IF_ERROR(FromGrpc(stub.ListInstances(context.get(), request, &response)));
    for (const auto& s : response.instances()) out->push_back(s);
    *total = response.total();
    token = response.next_page_token();
  } while (all && !token.empty());
  return core::Status::Ok();
}

// Forget's answer: {"removed":[ids],"dry_run":B}, or "forgot N instance(s): ids".
int PrintRemoved(const GlobalOptions& global, const std::vector<std::int64_t>& removed,
                 bool dry_run) {
  if (global.json) {
    std::cout << json{{"removed", removed}, {"dry_run", dry_run}}.dump() << "\n";
  } else {
    std::printf("%s %zu instance(s):", dry_run ? "would forget" : "forgot", removed.size());
    for (const std::int64_t id : removed) std::printf(" %lld", static_cast<long long>(id));
    std::printf("\n");
  }
  return kExitOk;
}

// `forget --mesh model.obj`: every instance taught from a mesh of that file name (its source,
// "mesh:<name> ...", see client/mesh_entries.h), one Forget per id.
int ForgetMesh(const GlobalOptions& global, const std::string& mesh, bool dry_run) {
  auto stub = MakeStub(global);
  std::vector<v1::InstanceSummary> instances;
  std::int64_t total = 0;
  const core::Status fetched = FetchInstances(*stub, global, "", true, 1000, &instances, &total);
  if (!fetched.ok()) return ReportError(fetched);
  const std::string prefix = "mesh:" + std::filesystem::path(mesh).filename().string() + " ";
  std::vector<std::int64_t> removed;
  for (const v1::InstanceSummary& s : instances) {
    if (s.source().rfind(prefix, 0) != 0) continue;
    v1::ForgetRequest request;
    request.set_id(s.id());
    request.set_dry_run(dry_run);
    v1::ForgetResponse response;
    auto context = MakeContext(global);
    const grpc::Status status = stub->Forget(context.get(), request, &response);
    if (!status.ok()) return ReportError(status);
    removed.insert(removed.end(), response.removed().begin(), response.removed().end());
  }
  return PrintRemoved(global, removed, dry_run);
}

}  // namespace

int RunForget(const GlobalOptions& global, const ForgetOptions& options) {
  if (!options.mesh.empty()) return ForgetMesh(global, options.mesh, options.dry_run);
  if (options.label.empty() && options.id == 0)
    return ReportUsage("forget needs --id N or --label L");
  v1::ForgetRequest request;
  request.set_dry_run(options.dry_run);
  if (!options.label.empty()) {
    request.set_label(options.label);
  } else {
    request.set_id(options.id);
  }
  v1::ForgetResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->Forget(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  return PrintRemoved(global, {response.removed().begin(), response.removed().end()},
                      options.dry_run);
}

int RunList(const GlobalOptions& global, const ListOptions& options) {
  std::vector<v1::InstanceSummary> instances;
  std::int64_t total = 0;
  const core::Status status = FetchInstances(*MakeStub(global), global, options.label, options.all,
                                             options.page_size, &instances, &total);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    json list = json::array();
    for (const auto& s : instances) list.push_back(SummaryJson(s));
    std::cout << json{{"instances", list}, {"total_count", total}}.dump() << "\n";
    return kExitOk;
  }
  std::printf("%-8s %-24s %-8s %-5s %s\n", "ID", "LABELS", "POINTS", "PRIMS", "NAME");
  for (const auto& s : instances) {
    std::printf("%-8lld %-24s %-8llu %-5d %s\n", static_cast<long long>(s.id()),
                JoinLabels(s.labels()).c_str(), static_cast<unsigned long long>(s.points()),
                s.primitives(), core::Printable(s.name()).c_str());
  }
  if (static_cast<std::int64_t>(instances.size()) < total) {
    std::printf("(%zu of %lld shown; --all for every instance)\n", instances.size(),
                static_cast<long long>(total));
  }
  return kExitOk;
}

int RunShow(const GlobalOptions& global, std::int64_t id) {
  v1::GetInstanceRequest request;
  request.set_id(id);
  v1::GetInstanceResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->GetInstance(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    json primitives = json::array();
    for (const auto& p : response.primitives()) {
      primitives.push_back(
          {{"type", p.type()},
           {"inlier_count", p.inliers()},
           {"point_count", p.points()},
           {"area_m2", p.area_m2()},
           {"volume_m3", p.volume_m3()},
           {"radius_m", p.radius_m()},
           {"coefficients", std::vector<float>(p.coefficients().begin(), p.coefficients().end())}});
    }
    json out = SummaryJson(response.instance());
    out["primitives"] = primitives;
    out["descriptor"] =
        std::vector<float>(response.shape_descriptor().begin(), response.shape_descriptor().end());
    std::cout << out.dump() << "\n";
    return kExitOk;
  }
  const auto& s = response.instance();
  std::printf(
      "instance %lld\n  labels: %s\n  name: %s\n  source: %s\n  sha256: %s\n  note: %s\n"
      "  created: %s\n  points: %llu\n  IB3 record: %d/%d\n"
      "  descriptor: %d values\n  primitives:\n",
      static_cast<long long>(s.id()), JoinLabels(s.labels()).c_str(),
      core::Printable(s.name()).c_str(), core::Printable(s.source(), 1024).c_str(),
      core::Printable(s.content_sha256(), 64).c_str(), core::Printable(s.note(), 4096).c_str(),
      IsoTime(s.created_unix_ms()).c_str(), static_cast<unsigned long long>(s.points()),
      s.successes(), s.attempts(), response.shape_descriptor_size());
  for (const auto& p : response.primitives()) {
    std::printf("    %-8s inliers %-6d area %.4f m2  volume %.5f m3  radius %.3f m\n",
                p.type().c_str(), p.inliers(), p.area_m2(), p.volume_m3(), p.radius_m());
  }
  return kExitOk;
}

int RunStatus(const GlobalOptions& global) {
  v1::GetStatusResponse r;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->GetStatus(context.get(), {}, &r);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    json labels = json::object();
    for (const auto& [label, count] : r.labels()) labels[label] = count;
    const auto& l = r.limits();
    std::cout << json{{"version", r.version()},
                      {"serving", r.serving()},
                      {"uptime_s", r.uptime_s()},
                      {"instance_count", r.instances()},
                      {"label_counts", labels},
                      {"similarity", r.similarity()},
                      {"learner", r.learner()},
                      {"k", r.k()},
                      {"store_path", r.store_path()},
                      {"store_size_bytes", r.store_size_bytes()},
                      {"store_error", r.store_error()},
                      {"schema_version", r.schema_version()},
                      {"in_flight", r.in_flight()},
                      {"limits",
                       {{"max_cloud_bytes", l.max_cloud_bytes()},
                        {"max_points", l.max_points()},
                        {"max_concurrent_requests", l.max_concurrent_requests()},
                        {"max_labels", l.max_labels()},
                        {"max_label_length", l.max_label_length()}}}}
                     .dump()
              << "\n";
    return kExitOk;
  }
  std::printf("affordanced %s, %s, up %.0f s\n", r.version().c_str(),
              r.serving() ? "serving" : "not serving", r.uptime_s());
  std::printf("learner %s, similarity %s, k %d\n", r.learner().c_str(), r.similarity().c_str(),
              r.k());
  std::printf("store %s (%lld bytes, schema %d)\n", r.store_path().c_str(),
              static_cast<long long>(r.store_size_bytes()), r.schema_version());
  if (!r.store_error().empty()) {
    std::printf(
        "DEGRADED: the store cannot be reached (%s); classify answers from memory, "
        "teach and forget are refused\n",
        core::Printable(r.store_error(), 256).c_str());
  }
  std::printf("limits: %llu bytes, %llu points, %d in flight (now %d)\n",
              static_cast<unsigned long long>(r.limits().max_cloud_bytes()),
              static_cast<unsigned long long>(r.limits().max_points()),
              r.limits().max_concurrent_requests(), r.in_flight());
  std::printf("%lld instances\n", static_cast<long long>(r.instances()));
  std::map<std::string, std::int64_t> sorted(r.labels().begin(), r.labels().end());
  for (const auto& [label, count] : sorted) {
    std::printf("  %-24s %lld\n", label.c_str(), static_cast<long long>(count));
  }
  return kExitOk;
}

int RunHealth(const GlobalOptions& global, const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(MakeChannel(global));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  auto context = MakeContext(global);
  grpc::Status status = stub->Check(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  const std::string state =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  if (global.json) {
    std::cout << json{{"status", state}}.dump() << "\n";
  } else {
    std::printf("%s\n", state.c_str());
  }
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitOther;
}

namespace {

// GetInstance with the cloud `options` asks for: the stored one, or the one taught.
grpc::Status FetchCloud(v1::Affordance::Stub& stub, const GlobalOptions& global, std::int64_t id,
                        bool as_taught, std::string* pcd) {
  v1::GetInstanceRequest request;
  request.set_id(id);
  request.set_include_cloud(!as_taught);
  request.set_include_taught_cloud(as_taught);
  v1::GetInstanceResponse response;
  auto context = MakeContext(global);
  const grpc::Status status = stub.GetInstance(context.get(), request, &response);
  *pcd = as_taught ? response.taught_cloud_pcd() : response.cloud_pcd();
  return status;
}

core::Status WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.flush();
  if (!out) return core::Internal("cannot write " + path.string());  // exit 1, as documented
  return core::Status::Ok();
}

// `export ID FILE`: {"id":I,"file":F,"as_taught":B,"point_count":N}.
int ExportOne(const GlobalOptions& global, const ExportOptions& options) {
  std::int64_t id = 0;
  const std::string& text = options.targets[0];
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 18 || (id = std::stoll(text)) <= 0) {
    return ReportUsage("export: '" + text + "' is not an instance id (export DIR, or ID FILE)");
  }
  const std::string& file = options.targets[1];
  std::string pcd;
  const grpc::Status status = FetchCloud(*MakeStub(global), global, id, options.as_taught, &pcd);
  if (!status.ok()) return ReportError(status);
  auto cloud = core::ReadPcd(pcd);
  if (!cloud.ok())
    return ReportError(core::Internal("the daemon's cloud: " + cloud.status().message()));
  const core::Status written = WriteBytes(file, pcd);
  if (!written.ok()) return ReportError(written);
  if (global.json) {
    std::cout << json{{"id", id},
                      {"file", file},
                      {"as_taught", options.as_taught},
                      {"point_count", cloud->size()}}
                     .dump()
              << "\n";
  } else {
    std::printf("exported instance %lld (%zu points, %s) to %s\n", static_cast<long long>(id),
                cloud->size(), options.as_taught ? "as taught" : "as stored", file.c_str());
  }
  return kExitOk;
}

}  // namespace

int RunExport(const GlobalOptions& global, const ExportOptions& options) {
  if (options.targets.size() == 2) return ExportOne(global, options);
  const std::string& directory = options.targets.at(0);
  auto stub = MakeStub(global);
  std::vector<v1::InstanceSummary> instances;
  std::int64_t total = 0;
  const core::Status fetched = FetchInstances(*stub, global, "", true, 1000, &instances, &total);
  if (!fetched.ok()) return ReportError(fetched);
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    return ReportError(
        core::InvalidArgument("cannot create " + directory + ": " + error.message()));
  }
  std::ofstream manifest(std::filesystem::path(directory) / "manifest.csv");
  manifest << "file,label\n";
  int written = 0;
  std::vector<std::int64_t> skipped;  // forgotten meanwhile, or (--as-taught) no taught cloud
  for (const auto& summary : instances) {
    std::string pcd;
    const grpc::Status status = FetchCloud(*stub, global, summary.id(), options.as_taught, &pcd);
    if (status.error_code() == grpc::StatusCode::NOT_FOUND) {
      skipped.push_back(summary.id());
      continue;
    }
    if (!status.ok()) return ReportError(status);
    const std::string file = "instance_" + std::to_string(summary.id()) + ".pcd";
    const core::Status wrote = WriteBytes(std::filesystem::path(directory) / file, pcd);
    if (!wrote.ok()) return ReportError(wrote);
    manifest << file << "," << JoinLabels(summary.labels()) << "\n";
    ++written;
  }
  manifest.flush();
  if (!manifest) {
    return ReportError(core::Internal("cannot write manifest.csv in " + directory));
  }
  if (global.json) {
    std::cout << json{{"exported_count", written},
                      {"directory", directory},
                      {"as_taught", options.as_taught},
                      {"skipped", skipped}}
                     .dump()
              << "\n";
  } else {
    std::printf("exported %d instance(s) %s to %s\n", written,
                options.as_taught ? "as taught" : "as stored", directory.c_str());
    if (!skipped.empty()) {
      std::printf("skipped %zu (forgotten meanwhile%s):", skipped.size(),
                  options.as_taught ? ", or no taught cloud kept" : "");
      for (const std::int64_t id : skipped) std::printf(" %lld", static_cast<long long>(id));
      std::printf("\n");
    }
  }
  return kExitOk;
}

int RunBackup(const GlobalOptions& global) {
  v1::BackupRequest request;  // the daemon names the file, in its backup directory
  v1::BackupResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->Backup(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    std::cout << json{{"path", response.path()}, {"size_bytes", response.size_bytes()}}.dump()
              << "\n";
  } else {
    std::printf("backed up to %s (%lld bytes)\n", response.path().c_str(),
                static_cast<long long>(response.size_bytes()));
  }
  return kExitOk;
}

}  // namespace affordance::client
