#include "server/notify.h"

#include <systemd/sd-daemon.h>

#include <algorithm>

namespace affordance::server {

bool NotifySystemd(const std::string& state) { return sd_notify(0, state.c_str()) > 0; }

std::chrono::microseconds SystemdWatchdogInterval() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return std::chrono::microseconds(0);
  return std::chrono::microseconds(usec);
}

struct Watchdog::Shared {
  std::chrono::microseconds interval;
  std::shared_ptr<Heartbeat> heartbeat;
  Check check;
  Notify notify;
  std::mutex mutex;
  std::condition_variable cv;
  bool stopping = false;
  std::atomic<bool> check_running{false};

  bool SleepFor(std::chrono::microseconds d) {  // false when stopping
    std::unique_lock lock(mutex);
    return !cv.wait_for(lock, d, [this] { return stopping; });
  }
};

Watchdog::Watchdog(std::chrono::microseconds interval, std::shared_ptr<Heartbeat> heartbeat,
                   Check check, Notify notify)
    : shared_(std::make_shared<Shared>()) {
  shared_->interval = interval;
  shared_->heartbeat = std::move(heartbeat);
  shared_->check = std::move(check);
  shared_->notify = std::move(notify);
  const auto check_period = std::clamp(interval / 4, std::chrono::microseconds(20'000),
                                       std::chrono::microseconds(1'000'000));
  checker_ = std::thread([s = shared_, check_period] {
    do {
      s->check_running = true;
      const bool ok = s->check();
      s->check_running = false;
      if (ok) s->heartbeat->Touch();
    } while (s->SleepFor(check_period));
  });
  pinger_ = std::thread([s = shared_] {
    do {
      if (s->heartbeat->FreshWithin(s->interval / 2)) s->notify("WATCHDOG=1");
    } while (s->SleepFor(s->interval / 4));
  });
}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(shared_->mutex);
    shared_->stopping = true;
  }
  shared_->cv.notify_all();
  pinger_.join();
  // A check that is stuck (the very failure the watchdog reports) must not hang the shutdown.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (shared_->check_running && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (shared_->check_running) {
    checker_.detach();
  } else {
    checker_.join();
  }
}

}  // namespace affordance::server
