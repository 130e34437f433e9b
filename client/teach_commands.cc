// classify, teach, import: the commands that upload clouds.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/answer_text.h"
#include "client/commands.h"
#include "client/mesh_entries.h"
#include "config/manifest.h"

namespace affordance::client {
namespace {

using nlohmann::json;

json ErrorJson(const core::Status& status) {
  return {{"code", core::StatusCodeName(status.code())}, {"message", status.message()}};
}

json ClassifyJson(const std::string& file, const v1::ClassifyResponse& r) {
  json labels = json::array();
  for (const auto& l : r.labels()) labels.push_back({{"label", l.label()}, {"score", l.score()}});
  json nearest = json::array();
  for (const auto& n : r.nearest()) {
    nearest.push_back({{"id", n.id()},
                       {"labels", std::vector<std::string>(n.labels().begin(), n.labels().end())},
                       {"similarity", n.similarity()}});
  }
  json primitives = json::array();
  for (const auto& p : r.primitives()) {
    primitives.push_back({{"type", p.type()},
                          {"inlier_count", p.inliers()},
                          {"area_m2", p.area_m2()},
                          {"volume_m3", p.volume_m3()},
                          {"radius_m", p.radius_m()}});
  }
  json views = json::array();
  for (const auto& v : r.views()) views.push_back({{"overlap", v.overlap()}, {"rms_m", v.rms_m()}});
  const auto& t = r.timing();
  return {{"file", file},
          {"label", r.label()},
          {"confidence", r.confidence()},
          {"nearest_label", r.nearest_label()},
          {"calibrated", r.calibrated()},
          {"views", views},
          {"labels", labels},
          {"nearest", nearest},
          {"primitives", primitives},
          {"input_point_count", r.input_points()},
          {"preprocessed_point_count", r.preprocessed_points()},
          {"object_point_count", r.object_points()},
          {"timing_ms",
           {{"decode", t.decode_ms()},
            {"preprocess", t.preprocess_ms()},
            {"describe", t.describe_ms()},
            {"classify", t.classify_ms()},
            {"total", t.total_ms()}}}};
}

void PrintClassify(const std::string& file, const v1::ClassifyResponse& r) {
  std::printf("%s\n", file.c_str());
  std::printf("  answer: %s%s\n", AnswerText(r.label(), r.nearest_label(), r.confidence()).c_str(),
              r.calibrated() ? "" : " (uncalibrated: vote share)");
  std::printf("  %-24s %s\n", "LABEL", "SCORE");
  for (const auto& l : r.labels()) std::printf("  %-24s %.3f\n", l.label().c_str(), l.score());
  std::printf("  nearest:");
  for (const auto& n : r.nearest()) {
    std::string labels;
    for (const auto& l : n.labels()) labels += (labels.empty() ? "" : ";") + l;
    std::printf(" #%lld %s (%.3f)", static_cast<long long>(n.id()), labels.c_str(), n.similarity());
  }
  std::printf("\n  primitives:");
  for (const auto& p : r.primitives()) {
    std::printf(" %s(%d pts, %.3f m2)", p.type().c_str(), p.inliers(), p.area_m2());
  }
  const auto& t = r.timing();
  std::printf(
      "\n  points %llu -> %llu, object %llu; ms: decode %.1f, preprocess %.1f, describe %.1f, "
      "classify %.1f\n",
      static_cast<unsigned long long>(r.input_points()),
      static_cast<unsigned long long>(r.preprocessed_points()),
      static_cast<unsigned long long>(r.object_points()), t.decode_ms(), t.preprocess_ms(),
      t.describe_ms(), t.classify_ms());
}

// Further views of one object (`--view FILE`), read into the request's `views`.
core::Status AddViews(const std::vector<std::string>& files,
                      google::protobuf::RepeatedPtrField<v1::Cloud>* views) {
  for (const std::string& file : files) {
    AFF_RETURN_IF_ERROR(ReadFileBytes(file, views->Add()->mutable_file()));
  }
  return core::Status::Ok();
}

core::Status TeachBytes(v1::Affordance::Stub& stub, const GlobalOptions& global,
                        std::string cloud_bytes, const std::vector<std::string>& labels,
                        bool force_store, const std::string& name, const std::string& source,
                        const std::string& note, v1::TeachResponse* response,
                        const std::vector<std::string>& views = {}, bool skip_duplicate = false) {
  v1::TeachRequest request;
  *request.mutable_cloud()->mutable_file() = std::move(cloud_bytes);
  AFF_RETURN_IF_ERROR(AddViews(views, request.mutable_views()));
  for (const std::string& label : labels) request.add_labels(label);
  request.set_force_store(force_store);
  request.set_name(name);
  request.set_source(source);
  request.set_note(note);
  request.set_skip_duplicate(skip_duplicate);
  auto context = MakeContext(global);
  return FromGrpc(stub.Teach(context.get(), request, response));
}

core::Status TeachOne(v1::Affordance::Stub& stub, const GlobalOptions& global,
                      const std::string& file, const std::vector<std::string>& labels,
                      bool force_store, const std::string& name, const std::string& source,
                      const std::string& note, v1::TeachResponse* response,
                      const std::vector<std::string>& views = {}, bool skip_duplicate = false) {
  std::string bytes;
  AFF_RETURN_IF_ERROR(ReadFileBytes(file, &bytes));
  return TeachBytes(stub, global, std::move(bytes), labels, force_store, name, source, note,
                    response, views, skip_duplicate);
}

}  // namespace

std::string CheckClassifyInputs(const ClassifyOptions& options) {
  if (!options.kinect && options.files.empty()) {
    return "classify: no input; give one or more FILEs, - for standard input, or --kinect";
  }
  if (options.kinect && !options.files.empty())
    return "classify takes FILE... or --kinect, not both";
  if (!options.views.empty() && options.files.size() != 1) {
    return "--view needs exactly one FILE (the first view)";
  }
  if (std::count(options.files.begin(), options.files.end(), "-") +
          std::count(options.views.begin(), options.views.end(), "-") >
      1) {
    return "standard input (-) can be read only once";
  }
  return "";
}

int RunClassify(const GlobalOptions& global, const ClassifyOptions& options) {
  const std::string usage = CheckClassifyInputs(options);
  if (!usage.empty()) return ReportUsage(usage);
  auto stub = MakeStub(global);
  json results = json::array();
  int exit_code = kExitOk;
  const std::vector<std::string> inputs =
      options.kinect ? std::vector<std::string>{"kinect"} : options.files;
  for (const std::string& file : inputs) {
    v1::ClassifyRequest request;
    v1::ClassifyResponse response;
    core::Status status;
    if (options.kinect) {
      request.set_source(v1::CLOUD_SOURCE_KINECT);
      request.mutable_kinect()->set_frames(options.frames);
    } else {
      status = ReadFileBytes(file, request.mutable_cloud()->mutable_file());
      if (status.ok()) status = AddViews(options.views, request.mutable_views());
    }
    if (status.ok()) {
      request.mutable_options()->set_similarity(options.similarity);
      request.mutable_options()->set_k(options.k);
      auto context = MakeContext(global);
      status = FromGrpc(stub->Classify(context.get(), request, &response));
    }
    if (!status.ok()) {
      if (exit_code == kExitOk) exit_code = ExitCodeFor(status.code());
      if (global.json) {
        results.push_back({{"file", file}, {"error", ErrorJson(status)}});
      } else {
        std::cerr << file << ": ";
        ReportError(status);
      }
      continue;
    }
    if (global.json) {
      results.push_back(ClassifyJson(file, response));
    } else {
      PrintClassify(file, response);
    }
  }
  if (global.json) std::cout << json{{"results", results}}.dump() << "\n";
  return exit_code;
}

namespace {

// `teach --label L model.obj`: every rendered view taught as an instance with its provenance.
// Renders a mesh file and teaches each view with its provenance; the ids stored go to `ids`.
core::Status TeachMeshViews(v1::Affordance::Stub& stub, const GlobalOptions& global,
                            const std::string& file, const std::vector<std::string>& labels,
                            bool force_store, const MeshSampling& sampling, std::size_t* views,
                            std::vector<std::int64_t>* ids) {
  auto uploads = RenderMeshForTeach(file, sampling, 1);
  if (!uploads.ok()) return AsBadInput(uploads.status());
  *views = uploads->size();
  for (MeshViewUpload& view : *uploads) {
    v1::TeachResponse response;
    AFF_RETURN_IF_ERROR(TeachBytes(stub, global, std::move(view.pcd), labels, force_store,
                                   view.name, view.source, view.note, &response));
    if (response.stored()) ids->push_back(response.id());
  }
  return core::Status::Ok();
}

int RunTeachMesh(const GlobalOptions& global, const TeachOptions& options) {
  MeshSampling sampling;
  sampling.render.views.views_per_mesh = options.mesh_views;
  sampling.load.scale = options.mesh_scale;
  sampling.load.y_up = options.mesh_y_up;
  auto stub = MakeStub(global);
  std::size_t views = 0;
  std::vector<std::int64_t> ids;
  const core::Status status = TeachMeshViews(*stub, global, options.file, options.labels,
                                             options.force_store, sampling, &views, &ids);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    std::cout << json{{"views", views}, {"stored", ids}}.dump() << "\n";
  } else {
    std::printf("taught %zu rendered views of %s, stored %zu\n", views, options.file.c_str(),
                ids.size());
  }
  return kExitOk;
}

}  // namespace

int RunTeach(const GlobalOptions& global, const TeachOptions& options) {
  if (mesh::IsMeshFile(options.file)) return RunTeachMesh(global, options);
  if (std::count(options.views.begin(), options.views.end(), "-") + (options.file == "-") > 1) {
    return ReportUsage("standard input (-) can be read only once");
  }
  auto stub = MakeStub(global);
  v1::TeachResponse response;
  const core::Status status =
      TeachOne(*stub, global, options.file, options.labels, options.force_store, options.name,
               options.source, options.note, &response, options.views);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    std::cout << json{{"id", response.id()},
                      {"stored", response.stored()},
                      {"correct", response.correct()},
                      {"dropped", std::vector<std::int64_t>(response.dropped().begin(),
                                                            response.dropped().end())}}
                     .dump()
              << "\n";
  } else if (response.stored()) {
    std::printf("stored as instance %lld\n", static_cast<long long>(response.id()));
  } else {
    std::printf("not stored (the learner already classifies it %s)\n",
                response.correct() ? "correctly" : "this way");
  }
  return kExitOk;
}

int RunImport(const GlobalOptions& global, const ImportOptions& options) {
  auto entries = config::ReadManifestFile(options.manifest);
  if (!entries.ok()) return ReportError(AsBadInput(entries.status()));
  auto stub = MakeStub(global);
  const bool tty = isatty(STDERR_FILENO) != 0;
  int stored = 0, taught = 0, exit_code = kExitOk;
  json failed = json::array(), duplicates = json::array();
  const std::size_t total = entries->size();
  for (std::size_t i = 0; i < total; ++i) {
    const config::ManifestEntry& entry = (*entries)[i];
    if (tty) std::fprintf(stderr, "\r[%zu/%zu] %s\033[K", i + 1, total, entry.file.c_str());
    v1::TeachResponse response;
    core::Status status;
    if (mesh::IsMeshFile(entry.file)) {  // every rendered view (default sampling) is taught
      std::size_t views = 0;
      std::vector<std::int64_t> ids;
      status = TeachMeshViews(*stub, global, entry.file, entry.labels, options.force_store, {},
                              &views, &ids);
      response.set_stored(!ids.empty());
    } else {
      status = TeachOne(*stub, global, entry.file, entry.labels, options.force_store,
                        std::filesystem::path(entry.file).filename().string(),
                        "import:" + options.manifest, "", &response, {}, !options.allow_duplicates);
    }
    if (!status.ok()) {
      if (exit_code == kExitOk) exit_code = ExitCodeFor(status.code());
      if (tty) std::fprintf(stderr, "\n");
      std::cerr << entry.file << ": ";
      ReportError(status, /*json_document=*/false);
      failed.push_back({{"file", entry.file}, {"error", ErrorJson(status)}});
      if (status.code() == core::StatusCode::kUnavailable) break;  // no point going on
      continue;
    }
    if (response.duplicate_of() != 0) {
      duplicates.push_back({{"file", entry.file}, {"duplicate_of", response.duplicate_of()}});
      continue;
    }
    ++taught;
    stored += response.stored() ? 1 : 0;
  }
  if (tty) std::fprintf(stderr, "\n");
  if (global.json) {
    std::cout << json{{"taught_count", taught},
                      {"stored_count", stored},
                      {"duplicate_count", duplicates.size()},
                      {"duplicates", duplicates},
                      {"failed", failed}}
                     .dump()
              << "\n";
  } else {
    std::printf("taught %d of %zu, stored %d", taught, total, stored);
    if (!duplicates.empty()) {
      std::printf("; %zu already known by content (--allow-duplicates teaches them again)",
                  duplicates.size());
    }
    std::printf("\n");
  }
  return exit_code;
}

}  // namespace affordance::client
