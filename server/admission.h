#pragma once
// Admission control: a counting limit on work in flight. A call that finds the limit reached is
// refused (RESOURCE_EXHAUSTED) instead of queueing behind seconds of similarity computations.
#include <atomic>
#include <optional>

namespace affordance::server {

class Admission {
 public:
  explicit Admission(int max_in_flight) : max_(max_in_flight) {}

  // Holds one slot until destroyed.
  class Ticket {
   public:
    explicit Ticket(std::atomic<int>* count) : count_(count) {}
    Ticket(Ticket&& other) noexcept : count_(other.count_) { other.count_ = nullptr; }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    Ticket& operator=(Ticket&&) = delete;
    ~Ticket() {
      if (count_) count_->fetch_sub(1);
    }

   private:
    std::atomic<int>* count_;
  };

  // A ticket, or nothing when max_in_flight calls already hold one.
  std::optional<Ticket> TryEnter() {
    if (count_.fetch_add(1) >= max_) {
      count_.fetch_sub(1);
      return std::nullopt;
    }
    return Ticket(&count_);
  }
  int in_flight() const { return count_.load(); }
  int max_in_flight() const { return max_; }

 private:
  const int max_;
  std::atomic<int> count_{0};
};

}  // namespace affordance::server
