#pragma once
// affordanced's metrics, rendered in the Prometheus text exposition format (version 0.0.4).
// Labels are bounded sets only (method names, status codes): never instance ids or labels.
#include <grpcpp/support/status.h>

#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace affordance::server {

class Metrics {
 public:
  // Upper bounds (seconds) of the latency histogram buckets; +Inf is implicit.
  static constexpr std::array<double, 14> kLatencyBuckets = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30};

  void CallStarted() { in_flight_.fetch_add(1); }
  // `method` is the full gRPC name ("/affordance.v1.Affordance/Teach").
  void CallFinished(std::string_view method, grpc::StatusCode code, double seconds);

  // A gauge read when scraped (e.g. the knowledge base size). Register before serving.
  void AddGauge(std::string name, std::string help, std::function<double()> read);

  int in_flight() const { return in_flight_.load(); }
  // requests_total summed over methods for one code (tests, RESOURCE_EXHAUSTED = rejected).
  std::uint64_t CountWithCode(grpc::StatusCode code) const;

  std::string Render() const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kLatencyBuckets.size()> buckets{};  // non-cumulative
    std::uint64_t count = 0;
    double sum = 0;
  };
  struct Gauge {
    std::string name, help;
    std::function<double()> read;
  };

  std::atomic<int> in_flight_{0};
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;  // (method, code) -> count
  std::map<std::string, Histogram> latency_;                       // method -> histogram
  std::vector<Gauge> gauges_;
};

// affordanced_kinect_connected: 1 while the daemon holds an open Kinect, else 0. Process-wide (one
// daemon, one camera per process): server::KinectCamera sets it when it opens the device, when
// opening fails and when it drops a lost stream or is destroyed; every Metrics renders it.
void SetKinectConnected(bool connected);
bool KinectConnected();

}  // namespace affordance::server
