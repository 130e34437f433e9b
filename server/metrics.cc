#include "server/metrics.h"

#include <cmath>
#include <sstream>

#include "server/status_mapping.h"

namespace affordance::server {
namespace {

// Label values: backslash, double quote and newline escaped (exposition format).
std::string Escape(std::string_view value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string Number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  std::ostringstream s;
  s.precision(15);  // shortest round trip of the bucket bounds
  s << v;
  return s.str();
}

std::string_view MethodLabel(std::string_view method) {
  return !method.empty() && method[0] == '/' ? method.substr(1) : method;
}

std::atomic<bool> kinect_connected{false};

}  // namespace

void SetKinectConnected(bool connected) { kinect_connected.store(connected); }

bool KinectConnected() { return kinect_connected.load(); }

void Metrics::CallFinished(std::string_view method, grpc::StatusCode code, double seconds) {
  in_flight_.fetch_sub(1);
  const std::string name(MethodLabel(method));
  std::lock_guard lock(mutex_);
  ++requests_[{name, static_cast<int>(code)}];
  Histogram& h = latency_[name];
  std::size_t bucket = 0;
  while (bucket < kLatencyBuckets.size() && seconds > kLatencyBuckets[bucket]) ++bucket;
  if (bucket < kLatencyBuckets.size()) ++h.buckets[bucket];
  ++h.count;
  h.sum += seconds;
}

void Metrics::AddGauge(std::string name, std::string help, std::function<double()> read) {
  std::lock_guard lock(mutex_);
  gauges_.push_back({std::move(name), std::move(help), std::move(read)});
}

std::uint64_t Metrics::CountWithCode(grpc::StatusCode code) const {
  std::lock_guard lock(mutex_);
  std::uint64_t total = 0;
  for (const auto& [key, count] : requests_) {
    if (key.second == static_cast<int>(code)) total += count;
  }
  return total;
}

std::string Metrics::Render() const {
  std::ostringstream out;
  std::vector<Gauge> gauges;
  {
    std::lock_guard lock(mutex_);
    out << "# HELP affordanced_requests_total Finished gRPC calls by method and status code.\n"
        << "# TYPE affordanced_requests_total counter\n";
    for (const auto& [key, count] : requests_) {
      out << "affordanced_requests_total{method=\"" << Escape(key.first) << "\",code=\""
          << GrpcCodeName(static_cast<grpc::StatusCode>(key.second)) << "\"} " << count << "\n";
    }
    std::uint64_t rejected = 0;
    for (const auto& [key, count] : requests_) {
      if (key.second == static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED)) rejected += count;
    }
    out << "# HELP affordanced_rejected_total Calls refused for load (RESOURCE_EXHAUSTED).\n"
        << "# TYPE affordanced_rejected_total counter\n"
        << "affordanced_rejected_total " << rejected << "\n";
    out << "# HELP affordanced_request_duration_seconds gRPC call latency by method.\n"
        << "# TYPE affordanced_request_duration_seconds histogram\n";
    for (const auto& [method, h] : latency_) {
      const std::string label = "method=\"" + Escape(method) + "\"";
      std::uint64_t cumulative = 0;
      for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i) {
        cumulative += h.buckets[i];
        out << "affordanced_request_duration_seconds_bucket{" << label << ",le=\""
            << Number(kLatencyBuckets[i]) << "\"} " << cumulative << "\n";
      }
      out << "affordanced_request_duration_seconds_bucket{" << label << ",le=\"+Inf\"} " << h.count
          << "\n"
          << "affordanced_request_duration_seconds_sum{" << label << "} " << Number(h.sum) << "\n"
          << "affordanced_request_duration_seconds_count{" << label << "} " << h.count << "\n";
    }
    gauges = gauges_;
  }
  out << "# HELP affordanced_requests_in_flight gRPC calls being handled now.\n"
      << "# TYPE affordanced_requests_in_flight gauge\n"
      << "affordanced_requests_in_flight " << in_flight() << "\n"
      << "# HELP affordanced_kinect_connected 1 while a Kinect is open for capture, else 0.\n"
      << "# TYPE affordanced_kinect_connected gauge\n"
      << "affordanced_kinect_connected " << (KinectConnected() ? 1 : 0) << "\n";
  for (const Gauge& g : gauges) {  // read outside our lock: a gauge may take the service's
    out << "# HELP " << g.name << " " << g.help << "\n# TYPE " << g.name << " gauge\n"
        << g.name << " " << Number(g.read()) << "\n";
  }
  return out.str();
}

}  // namespace affordance::server
