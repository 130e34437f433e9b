// KnowledgeEngine: the clouds Load left in the store, read in the background.
#include <spdlog/spdlog.h>

#include <mutex>

#include "engine/knowledge_engine.h"

namespace affordance::engine {

void KnowledgeEngine::LoadCloudsLoop() {
  // Pages of 1 000: the exclusive lock is held only to move a page's clouds in, and the round
  // trips stay few (100 for a base of 100 000).
  constexpr int kPage = 1000, kRetryMs = 200;
  core::InstanceId after = 0;
  core::Status status;
  std::size_t loaded = 0;
  while (!clouds_stop_) {
    auto page = store_->LoadClouds(after, kPage);
    if (!page.ok() && page.status().code() == core::StatusCode::kUnavailable) {
      (void)NoteStore(page.status());  // the server is away: retry until it is back or Close
      for (int slept = 0; slept < kRetryMs && !clouds_stop_; slept += 50) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      continue;
    }
    if (!page.ok()) {
      status = page.status();
      spdlog::error("loading the knowledge base's clouds: {}", status.ToString());
      break;
    }
    (void)NoteStore(core::Status::Ok());
    if (page->empty()) break;
    after = page->back().first;
    std::unique_lock lock(mutex_);
    for (auto& [id, cloud] : *page) {
      // Instances taught or followed since Load came with their cloud.
      if (pending_cloud_points_.erase(id) > 0) learner_.AttachCloud(id, std::move(cloud));
    }
    loaded += page->size();
  }
  if (clouds_stop_ && status.ok())
    status = core::Unavailable("the daemon is shutting down");
  else if (status.ok())
    spdlog::info("loaded the clouds of {} instances", loaded);
  std::lock_guard lock(clouds_mutex_);
  clouds_pending_ = false;
  clouds_status_ = status;
  clouds_loaded_.notify_all();
}

core::Status KnowledgeEngine::AwaitClouds(const std::optional<core::LearnerConfig>& config,
                                          const core::CancelFn& cancelled) const {
  if (!learner_.ReadsClouds(config ? &*config : &config_.learner)) return core::Status::Ok();
  std::unique_lock lock(clouds_mutex_);
  while (clouds_pending_) {
    if (cancelled && cancelled()) return core::Cancelled("cancelled while the clouds load");
    clouds_loaded_.wait_for(lock, std::chrono::milliseconds(50));
  }
  return clouds_status_;
}

}  // namespace affordance::engine
