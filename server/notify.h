#pragma once
// systemd integration: sd_notify state changes (no-ops without $NOTIFY_SOCKET) and a watchdog
// that pings only while the daemon makes progress.
//
// Progress is a heartbeat: a self-check thread touches it after each successful probe (the
// caller's check, e.g. an in-process health call plus a knowledge base read) and every finished
// gRPC call touches it. The pinger sends WATCHDOG=1 every interval/4 only while the heartbeat is
// younger than interval/2, so a wedged service stops pinging and systemd restarts it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace affordance::server {

// sd_notify(0, state); false when not under systemd or the send failed.
bool NotifySystemd(const std::string& state);
// The watchdog interval systemd asked for ($WATCHDOG_USEC for this pid), zero when disabled.
std::chrono::microseconds SystemdWatchdogInterval();

class Heartbeat {
 public:
  using Clock = std::chrono::steady_clock;
  void Touch() { last_ns_.store(Clock::now().time_since_epoch().count()); }
  bool FreshWithin(Clock::duration max_age) const {
    return Clock::now().time_since_epoch().count() - last_ns_.load() <= max_age.count();
  }

 private:
  std::atomic<Clock::rep> last_ns_{Clock::now().time_since_epoch().count()};
};

class Watchdog {
 public:
  using Check = std::function<bool()>;
  using Notify = std::function<void(const std::string&)>;

  // Starts both threads; `check` may block (that is what it detects). `check` and `notify`
  // must stay callable as long as the process lives (a stuck checker is detached, not joined).
  Watchdog(std::chrono::microseconds interval, std::shared_ptr<Heartbeat> heartbeat, Check check,
           Notify notify);
  ~Watchdog();  // stops both threads; a checker stuck for 2 s is detached
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  struct Shared;  // owned jointly by the threads, so a detached checker outlives us safely
  std::shared_ptr<Shared> shared_;
  std::thread checker_, pinger_;
};

}  // namespace affordance::server
