#include "engine/review_writer.h"

#include <spdlog/spdlog.h>

#include <utility>

namespace affordance::engine {

ReviewWriter::ReviewWriter(ReviewQueue* queue, std::size_t max_pending)
    : queue_(queue), max_pending_(max_pending), thread_([this] { Run(); }) {}

ReviewWriter::~ReviewWriter() { Stop(); }

bool ReviewWriter::Offer(ReviewItem item) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || pending_.size() >= max_pending_) {
      ++dropped_;
      return false;
    }
    pending_.push_back(std::move(item));
  }
  changed_.notify_all();
  return true;
}

void ReviewWriter::WaitForPending() const {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return pending_.empty() && !writing_; });
}

void ReviewWriter::Stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::size_t ReviewWriter::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void ReviewWriter::Run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
    if (pending_.empty()) return;  // stopping, and everything is written
    ReviewItem item = std::move(pending_.front());
    pending_.pop_front();
    writing_ = true;
    lock.unlock();
    auto added = queue_->Add(std::move(item));
    if (!added.ok()) spdlog::warn("review queue: not kept: {}", added.status().message());
    lock.lock();
    writing_ = false;
    changed_.notify_all();
  }
}

}  // namespace affordance::engine
