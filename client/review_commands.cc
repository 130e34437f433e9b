// review: the daemon's review queue (uncertain answers kept for an operator), listing, teaching
// and dropping items.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/commands.h"
#include "client/iso_time.h"
#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "core/util/printable.h"
#include "drawing/scene_picture.h"

namespace affordance::client {
namespace {

using nlohmann::json;

json GuessesJson(const v1::ReviewItem& item) {
  json guesses = json::array();
  for (const auto& g : item.guesses())
    guesses.push_back({{"label", g.label()}, {"score", g.score()}});
  return guesses;
}

json ItemJson(const v1::ReviewItem& item) {
  return {{"id", item.id()},
          {"created", IsoTime(item.created_unix_ms())},
          {"created_unix_ms", item.created_unix_ms()},
          {"label", item.answer()},
          {"nearest_label", item.nearest_label()},
          {"confidence", item.confidence()},
          {"guesses", GuessesJson(item)},
          {"origin", item.origin()},
          {"point_count", item.points()}};
}

void PrintItem(const v1::ReviewItem& item) {
  std::string guesses;
  for (const auto& g : item.guesses()) {
    char score[16];
    std::snprintf(score, sizeof score, " %.2f", g.score());
    guesses += (guesses.empty() ? "" : ", ") + core::Printable(g.label(), 64) + score;
  }
  std::printf("%-6lld %s  %-10s (nearest: %s %.2f)  %-16s %6u points  guesses: %s\n",
              static_cast<long long>(item.id()), IsoTime(item.created_unix_ms()).c_str(),
              core::Printable(item.answer(), 64).c_str(),
              core::Printable(item.nearest_label(), 64).c_str(), item.confidence(),
              core::Printable(item.origin(), 64).c_str(), item.points(), guesses.c_str());
}

// The item's object cloud written as PCD (--export) and drawn (--picture: top and front views).
core::Status WriteItemFiles(const v1::ReviewItem& item, const ReviewOptions& options) {
  AFF_ASSIGN_OR_RETURN(const core::Cloud cloud, core::ReadPcd(item.cloud_pcd()));
  if (!options.export_file.empty())
    AFF_RETURN_IF_ERROR(core::WritePcdFile(options.export_file, cloud));
  if (options.picture.empty()) return core::Status::Ok();
  core::SceneSegmentation whole;
  core::SceneObject& object = whole.objects.emplace_back();
  for (std::uint32_t i = 0; i < cloud.size(); ++i) object.indices.push_back(i);
  return drawing::DrawScenePicture(cloud, whole,
                                   {"review " + std::to_string(item.id()) + ": " + item.answer()},
                                   options.picture);
}

int RunReviewList(const GlobalOptions& global) {
  v1::ListReviewsResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->ListReviews(context.get(), {}, &response);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    json items = json::array();
    for (const auto& item : response.items()) items.push_back(ItemJson(item));
    std::cout << json{{"items", items},
                      {"enabled", response.enabled()},
                      {"bytes", response.bytes()},
                      {"max_entries", response.max_entries()},
                      {"max_bytes", response.max_bytes()}}
                     .dump()
              << "\n";
    return kExitOk;
  }
  std::printf("%d uncertain answers kept (%llu of %llu bytes, at most %d)%s\n",
              response.items_size(), static_cast<unsigned long long>(response.bytes()),
              static_cast<unsigned long long>(response.max_bytes()), response.max_entries(),
              response.enabled() ? "" : "; keeping new ones is off (review.enabled)");
  for (const auto& item : response.items()) PrintItem(item);
  return kExitOk;
}

int RunReviewShow(const GlobalOptions& global, const ReviewOptions& options) {
  v1::ListReviewsRequest request;
  request.set_id(options.id);
  request.set_include_clouds(!options.picture.empty() || !options.export_file.empty());
  v1::ListReviewsResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->ListReviews(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  if (response.items_size() != 1) return ReportError(core::Internal("expected one review item"));
  const v1::ReviewItem& item = response.items(0);
  if (core::Status written = WriteItemFiles(item, options); !written.ok())
    return ReportError(written);
  if (global.json) {
    json out = ItemJson(item);
    if (!options.picture.empty()) out["picture"] = options.picture;
    if (!options.export_file.empty()) out["file"] = options.export_file;
    std::cout << out.dump() << "\n";
  } else {
    PrintItem(item);
  }
  return kExitOk;
}

int RunReviewResolve(const GlobalOptions& global, const ReviewOptions& options) {
  v1::ResolveReviewRequest request;
  request.set_id(options.id);
  for (const std::string& label : options.teach_labels) request.add_teach_labels(label);
  request.set_drop(options.drop);
  v1::ResolveReviewResponse response;
  auto context = MakeContext(global);
  grpc::Status status = MakeStub(global)->ResolveReview(context.get(), request, &response);
  if (!status.ok()) return ReportError(status);
  if (global.json) {
    json out = {{"review_id", options.id}, {"dropped", response.dropped()}};
    if (response.has_taught()) {
      out["id"] = response.taught().id();
      out["stored"] = response.taught().stored();
    }
    std::cout << out.dump() << "\n";
  } else if (response.dropped()) {
    std::printf("review %lld dropped\n", static_cast<long long>(options.id));
  } else {
    std::printf("review %lld taught: %s\n", static_cast<long long>(options.id),
                response.taught().stored()
                    ? ("stored as instance " + std::to_string(response.taught().id())).c_str()
                    : "not stored (the knowledge base already answers it right)");
  }
  return kExitOk;
}

}  // namespace

int RunReview(const GlobalOptions& global, const ReviewOptions& options) {
  const bool resolve = !options.teach_labels.empty() || options.drop;
  const bool files = !options.picture.empty() || !options.export_file.empty();
  if (options.id == 0 && (resolve || files))
    return ReportUsage("review: --teach, --drop, --picture and --export need an ID");
  if (resolve && files)
    return ReportUsage("review: --picture/--export do not go with --teach/--drop");
  if (options.id == 0) return RunReviewList(global);
  return resolve ? RunReviewResolve(global, options) : RunReviewShow(global, options);
}

}  // namespace affordance::client
