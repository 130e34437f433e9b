#pragma once
// Writes review items (engine/review_queue.h) on a thread of its own, so that Classify and
// ClassifyScene answer without waiting on the store: each durable item write costs the store's
// flush, and on the scene path it used to be paid by every call with an uncertain object, under
// the queue's one lock.
//
// At most review.max_entries items wait at once (more could not be kept anyway); an offer beyond
// that is dropped and counted. Readers that must see every offered item (listing, teaching or
// dropping a review) call WaitForPending first. Stop writes what is waiting, then ends the
// thread: nothing accepted is lost on an orderly close; a crash loses the items still waiting.
// Thread-safe.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <thread>

#include "engine/review_queue.h"

namespace affordance::engine {

class ReviewWriter {
 public:
  ReviewWriter(ReviewQueue* queue, std::size_t max_pending);
  ~ReviewWriter();
  ReviewWriter(const ReviewWriter&) = delete;
  ReviewWriter& operator=(const ReviewWriter&) = delete;

  // Hands the item to the writer and returns at once; false (the item is dropped) when
  // max_pending items are waiting already or the writer is stopped.
  bool Offer(ReviewItem item);
  // Returns once every item offered before the call is written (or its write failed).
  void WaitForPending() const;
  // Writes what is waiting, then stops; later offers are refused. Idempotent.
  void Stop();
  std::size_t dropped() const;  // offers refused so far

 private:
  void Run();

  ReviewQueue* const queue_;  // not owned
  const std::size_t max_pending_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;  // pending_, writing_ or stopping_ changed
  std::deque<ReviewItem> pending_;           // guarded
  bool writing_ = false;                     // guarded: an item is being written
  bool stopping_ = false;                    // guarded
  std::size_t dropped_ = 0;                  // guarded
  std::thread thread_;
};

}  // namespace affordance::engine
