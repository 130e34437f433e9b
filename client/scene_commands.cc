// classify --scene, capture, record: the commands about whole frames and the daemon's Kinect.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "client/answer_text.h"
#include "client/commands.h"
#include "core/io/cloud_reader.h"
#include "drawing/canvas.h"
#include "drawing/scene_picture.h"

namespace affordance::client {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json Floats(const google::protobuf::RepeatedField<float>& values) {
  return json(std::vector<float>(values.begin(), values.end()));
}

json ObjectJson(const v1::SceneObject& o) {
  json labels = json::array();
  for (const auto& l : o.labels()) labels.push_back({{"label", l.label()}, {"score", l.score()}});
  json nearest = json::array();
  for (const auto& n : o.nearest()) {
    nearest.push_back({{"id", n.id()},
                       {"labels", std::vector<std::string>(n.labels().begin(), n.labels().end())},
                       {"similarity", n.similarity()}});
  }
  json out = {{"label", o.label()},
              {"confidence", o.confidence()},
              {"nearest_label", o.nearest_label()},
              {"calibrated", o.calibrated()},
              {"labels", labels},
              {"predicted", std::vector<std::string>(o.predicted().begin(), o.predicted().end())},
              {"nearest", nearest},
              {"centroid", Floats(o.centroid())},
              {"box",
               {{"centre", Floats(o.box().centre())},
                {"axes", Floats(o.box().axes())},
                {"extents_m", Floats(o.box().extents_m())}}},
              {"point_count", o.points()},
              {"index_count", o.indices_size()},
              {"preprocessed_point_count", o.preprocessed_points()},
              {"primitive_count", o.primitives_size()}};
  if (!o.error().empty()) out["error"] = o.error();
  return out;
}

json SceneJson(const std::string& source, const v1::ClassifySceneResponse& r) {
  json objects = json::array();
  for (const auto& o : r.objects()) objects.push_back(ObjectJson(o));
  const auto& t = r.timing();
  return {{"file", source},
          {"objects", objects},
          {"support",
           {{"found", r.support().found()},
            {"normal", Floats(r.support().normal())},
            {"offset", r.support().offset()},
            {"inlier_point_count", r.support().inlier_points()}}},
          {"input_point_count", r.input_points()},
          {"width", r.width()},
          {"height", r.height()},
          {"timing_ms",
           {{"capture", t.capture_ms()},
            {"decode", t.decode_ms()},
            {"segment", t.segment_ms()},
            {"describe", t.describe_ms()},
            {"classify", t.classify_ms()},
            {"total", t.total_ms()}}}};
}

// The reply's per-stage profile (ms), in the order the daemon runs the stages.
json ProfileJson(const v1::SceneProfile& p) {
  return json::array(
      {json::array({"capture", p.capture_ms()}), json::array({"decode", p.decode_ms()}),
       json::array({"segment.voxel_grid", p.segment_voxel_grid_ms()}),
       json::array({"segment.support", p.segment_support_ms()}),
       json::array({"segment.clusters", p.segment_clusters_ms()}),
       json::array({"segment.merge", p.segment_merge_ms()}),
       json::array({"segment.objects", p.segment_objects_ms()}),
       json::array({"describe.preprocess", p.describe_preprocess_ms()}),
       json::array({"describe.features", p.describe_features_ms()}),
       json::array({"classify", p.classify_ms()}), json::array({"review", p.review_ms()}),
       json::array({"encode_cloud", p.encode_cloud_ms()}), json::array({"total", p.total_ms()})});
}

void PrintProfile(const v1::SceneProfile& p) {
  std::printf("  profile (ms):\n");
  for (const json& stage : ProfileJson(p))
    std::printf("    %-20s %9.2f\n", stage[0].get<std::string>().c_str(), stage[1].get<double>());
}

// What the render writes above an object: its predicted label set, else its best label.
std::string ObjectCaption(const v1::SceneObject& o) {
  if (!o.label().empty()) return AnswerText(o.label(), o.nearest_label(), o.confidence());
  std::string caption;
  for (const auto& l : o.predicted()) caption += (caption.empty() ? "" : "+") + l;
  if (caption.empty() && o.labels_size() > 0) caption = o.labels(0).label();
  return caption.empty() ? "?" : caption;
}

// The picture's caption of object k: "#k label score" (the score of the best label).
std::string PictureCaption(int k, const v1::SceneObject& o) {
  char score[16] = "";
  if (o.labels_size() > 0) std::snprintf(score, sizeof score, " %.2f", o.labels(0).score());
  return "#" + std::to_string(k) + " " + ObjectCaption(o) + score;
}

void PrintScene(const std::string& source, const v1::ClassifySceneResponse& r) {
  std::printf("%s: %ux%u, %d object(s), support plane %s\n", source.c_str(), r.width(), r.height(),
              r.objects_size(), r.support().found() ? "found" : "not found");
  for (int k = 0; k < r.objects_size(); ++k) {
    const v1::SceneObject& o = r.objects(k);
    std::string labels;
    for (const auto& l : o.labels()) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "%s%s %.3f", labels.empty() ? "" : ", ",
                    l.label().c_str(), l.score());
      labels += buffer;
    }
    if (!o.error().empty()) labels = "error: " + o.error();
    const auto c = [&](int i) { return o.centroid_size() > i ? o.centroid(i) : 0.0f; };
    std::printf("  #%-2d %-24s centroid (%.3f, %.3f, %.3f) m  %llu points  [%s]\n", k,
                ObjectCaption(o).c_str(), c(0), c(1), c(2),
                static_cast<unsigned long long>(o.points()), labels.c_str());
  }
  const auto& t = r.timing();
  std::printf(
      "  ms: capture %.1f, decode %.1f, segment %.1f, describe %.1f, classify %.1f, "
      "total %.1f\n",
      t.capture_ms(), t.decode_ms(), t.segment_ms(), t.describe_ms(), t.classify_ms(),
      t.total_ms());
}

// The reply's objects as core values (indices, centroid, box), for drawing::DrawScenePicture.
core::SceneSegmentation ToSegmentation(const v1::ClassifySceneResponse& r) {
  core::SceneSegmentation s;
  for (const auto& o : r.objects()) {
    core::SceneObject object;
    object.indices.assign(o.indices().begin(), o.indices().end());
    if (o.centroid_size() == 3) object.centroid = {o.centroid(0), o.centroid(1), o.centroid(2)};
    s.objects.push_back(std::move(object));
  }
  s.has_support = r.support().found() && r.support().normal_size() == 3;
  if (s.has_support) {
    s.support.normal = {r.support().normal(0), r.support().normal(1), r.support().normal(2)};
    s.support.offset = r.support().offset();
  }
  return s;
}

core::Status Invalid(const std::string& message) { return core::InvalidArgument(message); }

// Writes bytes through "<path>.tmp" renamed into place.
core::Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      return core::NotFound("cannot write " + tmp);
    }
  }
  std::error_code error;
  fs::rename(tmp, path, error);
  if (error) return core::NotFound("cannot write " + path);
  return core::Status::Ok();
}

core::Status Render(const std::string& cloud_bytes, const v1::ClassifySceneResponse& r,
                    const std::string& picture_path) {
  core::ReadLimits limits;
  limits.max_bytes = std::max<std::size_t>(limits.max_bytes, cloud_bytes.size());
  auto cloud = core::ReadCloud(cloud_bytes, limits);
  if (!cloud.ok()) return Invalid("cannot read the scene cloud: " + cloud.status().message());
  if (cloud->size() != r.input_points()) {
    return Invalid("the reply does not describe this cloud (point counts differ)");
  }
  std::vector<std::string> captions;
  for (int k = 0; k < r.objects_size(); ++k) captions.push_back(PictureCaption(k, r.objects(k)));
  const core::Status drawn =
      drawing::DrawScenePicture(*cloud, ToSegmentation(r), captions, picture_path);
  if (drawn.code() == core::StatusCode::kNotFound) return drawn;
  if (!drawn.ok()) return Invalid("cannot render: " + drawn.message());
  return core::Status::Ok();
}

}  // namespace

int RunClassifyScene(const GlobalOptions& global, const ClassifyOptions& options) {
  std::string usage = CheckClassifyInputs(options);
  if (usage.empty() && options.files.size() > 1) {
    usage = "classify --scene takes exactly one FILE, or --kinect";
  }
  if (usage.empty() && !options.render.empty()) {
    auto format = drawing::FormatForPath(options.render);
    if (!format.ok()) usage = "--render: " + format.status().message();
  }
  if (!usage.empty()) return ReportUsage(usage);
  v1::ClassifySceneRequest request;
  std::string source = "kinect";
  if (options.kinect) {
    request.set_source(v1::CLOUD_SOURCE_KINECT);
    request.mutable_kinect()->set_frames(options.frames);
    request.set_include_cloud(!options.render.empty());
  } else {
    source = options.files.front();
    const core::Status read = ReadFileBytes(source, request.mutable_cloud()->mutable_file());
    if (!read.ok()) return ReportError(read);
  }
  request.mutable_options()->set_similarity(options.similarity);
  request.mutable_options()->set_k(options.k);

  auto stub = MakeStub(global);
  v1::ClassifySceneResponse response;
  auto context = MakeContext(global);
  grpc::Status status = stub->ClassifyScene(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);

  if (!options.render.empty()) {
    const std::string& bytes = options.kinect ? response.cloud_pcd() : request.cloud().file();
    const core::Status rendered = Render(bytes, response, options.render);
    if (!rendered.ok()) return ReportError(rendered);
  }
  if (global.json) {
    json out = SceneJson(source, response);
    if (!options.render.empty()) out["render"] = options.render;
    if (options.profile) {
      json stages = json::object();
      for (const json& stage : ProfileJson(response.profile())) stages[stage[0]] = stage[1];
      out["profile_ms"] = stages;
    }
    std::cout << out.dump() << "\n";
  } else {
    PrintScene(source, response);
    if (options.profile) PrintProfile(response.profile());
    if (!options.render.empty()) std::printf("  rendered to %s\n", options.render.c_str());
  }
  return kExitOk;
}

int RunCapture(const GlobalOptions& global, const CaptureOptions& options) {
  v1::CaptureRequest request;
  request.mutable_kinect()->set_frames(options.frames);
  request.set_classify_scene(options.scene);
  auto stub = MakeStub(global);
  v1::CaptureResponse response;
  auto context = MakeContext(global);
  const grpc::Status status = stub->Capture(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  const core::Status written = WriteFileAtomically(options.out, response.cloud_pcd());
  if (!written.ok()) return ReportError(written);
  if (global.json) {
    json out = {{"file", options.out},
                {"width", response.width()},
                {"height", response.height()},
                {"valid_point_count", response.valid_points()},
                {"frame_count", response.frames()},
                {"timestamp_us", response.timestamp_us()},
                {"capture_ms", response.capture_ms()}};
    if (options.scene) out["scene"] = SceneJson("kinect", response.scene());
    std::cout << out.dump() << "\n";
  } else {
    std::printf("wrote %s: %ux%u, %llu valid points, %d frame(s), %.1f ms\n", options.out.c_str(),
                response.width(), response.height(),
                static_cast<unsigned long long>(response.valid_points()), response.frames(),
                response.capture_ms());
    if (options.scene) PrintScene(options.out, response.scene());
  }
  return kExitOk;
}

int RunRecord(const GlobalOptions& global, const RecordOptions& options) {
  std::error_code error;
  fs::create_directories(options.directory, error);
  if (error) {
    return ReportError(
        core::NotFound("cannot create " + options.directory + ": " + error.message()));
  }
  const std::string manifest_path = (fs::path(options.directory) / "manifest.csv").string();
  std::ofstream manifest(manifest_path, std::ios::trunc);
  if (!manifest) {
    return ReportError(core::NotFound("cannot write " + manifest_path));
  }
  // Written line by line, so that an interrupted recording still lists the frames it has.
  manifest << "file,timestamp_us,device_timestamp,valid_points,frames\n" << std::flush;
  auto stub = MakeStub(global);
  const bool tty = isatty(STDERR_FILENO) != 0;
  int recorded = 0;
  for (int i = 0; i < options.count; ++i) {
    if (i > 0 && options.interval_s > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options.interval_s));
    }
    v1::CaptureRequest request;
    request.mutable_kinect()->set_frames(options.average);
    v1::CaptureResponse response;
    auto context = MakeContext(global);
    const grpc::Status status = stub->Capture(context.get(), request, &response);
    if (!status.ok()) {
      if (tty) std::fprintf(stderr, "\n");
      std::fprintf(stderr, "recorded %d of %d frames\n", recorded, options.count);
      return ReportError(status);
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.pcd", i);
    const core::Status written =
        WriteFileAtomically((fs::path(options.directory) / name).string(), response.cloud_pcd());
    if (!written.ok()) return ReportError(written);
    manifest << name << "," << response.timestamp_us() << "," << response.device_timestamp() << ","
             << response.valid_points() << "," << response.frames() << "\n"
             << std::flush;
    ++recorded;
    if (tty) std::fprintf(stderr, "\r[%d/%d] %s\033[K", recorded, options.count, name);
  }
  if (tty) std::fprintf(stderr, "\n");
  if (global.json) {
    std::cout << json{{"directory", options.directory},
                      {"frame_count", recorded},
                      {"manifest", manifest_path}}
                     .dump()
              << "\n";
  } else {
    std::printf("recorded %d frame(s) into %s\n", recorded, options.directory.c_str());
  }
  return kExitOk;
}

}  // namespace affordance::client
