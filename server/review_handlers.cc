// AffordanceService's review queue handlers: engine::KnowledgeEngine's review calls
// (engine/review_queue.h) as ListReviews and ResolveReview.
#include "core/io/pcd_writer.h"
#include "server/affordance_service.h"
#include "server/engine_messages.h"
#include "server/run_call.h"

namespace affordance::server {
namespace {

void AddItem(const engine::ReviewSummary& summary, const core::Cloud* cloud,
             v1::ListReviewsResponse* out) {
  v1::ReviewItem* item = out->add_items();
  ToProto(summary, item);
  if (cloud != nullptr) item->set_cloud_pcd(core::WritePcd(*cloud, core::PcdEncoding::kBinary));
  out->set_bytes(out->bytes() + summary.bytes);
}

}  // namespace

grpc::Status AffordanceService::ListReviews(grpc::ServerContext* context,
                                            const v1::ListReviewsRequest* request,
                                            v1::ListReviewsResponse* response) {
  return RunCall("ListReviews", Access::kRead, context, [&](std::size_t* points) -> core::Status {
    const server::ReviewConfig& config = engine_->review_config();
    response->set_enabled(config.enabled);
    response->set_max_entries(config.max_entries);
    response->set_max_bytes(config.max_bytes);
    if (request->id() != 0) {
      AFF_ASSIGN_OR_RETURN(const engine::ReviewItem item, engine_->GetReview(request->id()));
      AddItem(item.summary, request->include_clouds() ? &item.cloud : nullptr, response);
      *points = item.cloud.size();
      return core::Status::Ok();
    }
    AFF_ASSIGN_OR_RETURN(const std::vector<engine::ReviewSummary> items, engine_->ListReviews());
    for (const engine::ReviewSummary& summary : items) {
      if (!request->include_clouds()) {
        AddItem(summary, nullptr, response);
        continue;
      }
      auto item = engine_->GetReview(summary.id);
      if (item.status().code() == core::StatusCode::kNotFound) continue;  // resolved meanwhile
      AFF_RETURN_IF_ERROR(item.status());
      AddItem(summary, &item->cloud, response);
      *points += item->cloud.size();
    }
    return core::Status::Ok();
  });
}

grpc::Status AffordanceService::ResolveReview(grpc::ServerContext* context,
                                              const v1::ResolveReviewRequest* request,
                                              v1::ResolveReviewResponse* response) {
  return RunCall("ResolveReview", Access::kWrite, context, [&](std::size_t*) -> core::Status {
    const bool teach = request->teach_labels_size() > 0;
    if (teach == request->drop()) {
      return core::InvalidArgument("give either teach_labels or drop");
    }
    if (request->drop()) {
      AFF_RETURN_IF_ERROR(engine_->DropReview(request->id()));
      response->set_dropped(true);
      return core::Status::Ok();
    }
    std::vector<std::string> labels(request->teach_labels().begin(), request->teach_labels().end());
    AFF_ASSIGN_OR_RETURN(const engine::TeachResult taught,
                         engine_->TeachReview(request->id(), std::move(labels),
                                              [context] { return context->IsCancelled(); }));
    ToProto(taught, response->mutable_taught());
    return core::Status::Ok();
  });
}

}  // namespace affordance::server
