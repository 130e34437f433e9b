// affordance_daemon_load: ClassifyScene over gRPC against a running affordanced, as a user's
// clients would call it. Teaches the knowledge base first when asked (--teach CSV --instances N:
// the CSV's "file,label" objects, force-stored round-robin until N instances), then for each
// client count of --clients (e.g. 1,16: the 1-client run is the baseline of the same run) runs
// that many concurrent clients for --seconds, each sending the --frame files round-robin (one
// channel per client), and reports requests/s, latency p50/p99 at the client, the daemon's own
// total and the median of every stage of the reply's profile. Table on stdout, --json FILE; the
// JSON's "frames" of each run gives, frame by frame, the requests, objects found, latency p50 and
// max at the client and the median of every stage (which frames make the p99, and where their
// time goes).
//   affordance_daemon_load --target HOST:PORT --frame F [--frame F2 ...] [--teach CSV
//     --instances N] [--clients 1,16] [--seconds 20] [--json FILE]
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "affordance/v1/affordance.grpc.pb.h"

namespace v1 = affordance::v1;
using Clock = std::chrono::steady_clock;

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

std::unique_ptr<v1::Affordance::Stub> NewStub(const std::string& target) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  args.SetInt("grpc.use_local_subchannel_pool", 1);  // one connection per client
  return v1::Affordance::NewStub(
      grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args));
}

// Force-stores the CSV's objects round-robin until `instances` are taught; false on an error.
bool Teach(const std::string& target, const std::string& csv, int instances) {
  const std::filesystem::path dir = std::filesystem::path(csv).parent_path();
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header file,label
  std::vector<std::pair<std::string, std::string>> objects;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    objects.emplace_back(ReadFile((dir / line.substr(0, comma)).string()), line.substr(comma + 1));
  }
  if (objects.empty()) return false;
  auto stub = NewStub(target);
  for (int i = 0; i < instances; ++i) {
    const auto& [bytes, label] = objects[i % objects.size()];
    v1::TeachRequest request;
    request.mutable_cloud()->set_file(bytes);
    request.add_labels(label);
    request.set_force_store(true);
    v1::TeachResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub->Teach(&context, request, &response);
    if (!status.ok()) {
      std::fprintf(stderr, "teach %d: %s\n", i, status.error_message().c_str());
      return false;
    }
  }
  return true;
}

struct Sample {
  double client_ms = 0;
  v1::SceneProfile profile;
  std::size_t frame = 0;  // index into --frame
  int objects = 0;
};

struct Run {
  int clients = 0;
  double seconds = 0;
  std::vector<Sample> samples;
  int errors = 0;
  std::string first_error;
};

Run Load(const std::string& target, const std::vector<std::string>& frames, int clients,
         double seconds) {
  Run run;
  run.clients = clients;
  std::vector<std::vector<Sample>> per(clients);
  std::atomic<int> errors{0};
  std::mutex error_mutex;
  const auto start = Clock::now();
  const auto stop = start + std::chrono::duration<double>(seconds);
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      auto stub = NewStub(target);
      for (std::size_t k = c; Clock::now() < stop; ++k) {
        v1::ClassifySceneRequest request;
        request.mutable_cloud()->set_file(frames[k % frames.size()]);
        v1::ClassifySceneResponse response;
        grpc::ClientContext context;
        const auto sent = Clock::now();
        const grpc::Status status = stub->ClassifyScene(&context, request, &response);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
        if (!status.ok()) {
          if (errors++ == 0) {
            std::lock_guard<std::mutex> lock(error_mutex);
            run.first_error = status.error_message();
          }
          continue;
        }
        per[c].push_back({ms, response.profile(), k % frames.size(), response.objects_size()});
      }
    });
  }
  for (auto& t : threads) t.join();
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  for (auto& p : per) run.samples.insert(run.samples.end(), p.begin(), p.end());
  run.errors = errors;
  return run;
}

// The median of every stage of the profiles of `samples`.
nlohmann::json StageMedians(const std::vector<const Sample*>& samples) {
  std::map<std::string, std::vector<double>> stages;
  const auto* descriptor = v1::SceneProfile::descriptor();
  const auto* reflection = v1::SceneProfile::GetReflection();
  for (const Sample* s : samples) {
    for (int f = 0; f < descriptor->field_count(); ++f)
      stages[descriptor->field(f)->name()].push_back(
          reflection->GetDouble(s->profile, descriptor->field(f)));
  }
  nlohmann::json stage_p50 = nlohmann::json::object();
  for (const auto& [name, values] : stages) stage_p50[name] = Percentile(values, 0.5);
  return stage_p50;
}

nlohmann::json Report(const Run& run, std::size_t frame_count) {
  std::vector<double> client_ms;
  std::vector<const Sample*> all;
  std::vector<std::vector<const Sample*>> by_frame(frame_count);
  for (const Sample& s : run.samples) {
    client_ms.push_back(s.client_ms);
    all.push_back(&s);
    by_frame[s.frame].push_back(&s);
  }
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t f = 0; f < frame_count; ++f) {
    std::vector<double> ms;
    for (const Sample* s : by_frame[f]) ms.push_back(s->client_ms);
    frames.push_back({{"frame", f},
                      {"requests", ms.size()},
                      {"objects", by_frame[f].empty() ? 0 : by_frame[f].front()->objects},
                      {"p50_ms", Percentile(ms, 0.5)},
                      {"max_ms", Percentile(ms, 1.0)},
                      {"profile_p50_ms", StageMedians(by_frame[f])}});
  }
  const nlohmann::json stage_p50 = StageMedians(all);
  return {{"clients", run.clients},
          {"seconds", run.seconds},
          {"requests", run.samples.size()},
          {"errors", run.errors},
          {"first_error", run.first_error},
          {"requests_per_s", run.samples.size() / run.seconds},
          {"p50_ms", Percentile(client_ms, 0.5)},
          {"p99_ms", Percentile(client_ms, 0.99)},
          {"max_ms", Percentile(client_ms, 1.0)},
          {"profile_p50_ms", stage_p50},
          {"frames", frames}};
}

}  // namespace

int main(int argc, char** argv) {
  std::string target = "127.0.0.1:50051", teach, json_path, clients_list = "1,16";
  std::vector<std::string> frame_files;
  int instances = 0;
  double seconds = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--target")
      target = value;
    else if (flag == "--frame")
      frame_files.push_back(value);
    else if (flag == "--teach")
      teach = value;
    else if (flag == "--instances")
      instances = std::stoi(value);
    else if (flag == "--clients")
      clients_list = value;
    else if (flag == "--seconds")
      seconds = std::stod(value);
    else if (flag == "--json")
      json_path = value;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (frame_files.empty()) {
    std::fprintf(stderr, "usage: affordance_daemon_load --target HOST:PORT --frame F ...\n");
    return 2;
  }
  if (!teach.empty() && instances > 0 && !Teach(target, teach, instances)) return 1;
  std::vector<std::string> frames;
  for (const auto& f : frame_files) frames.push_back(ReadFile(f));
  nlohmann::json runs = nlohmann::json::array();
  std::printf("%8s %9s %9s %9s %9s %7s\n", "clients", "req/s", "p50_ms", "p99_ms", "requests",
              "errors");
  std::stringstream list(clients_list);
  for (std::string item; std::getline(list, item, ',');) {
    const nlohmann::json r = Report(Load(target, frames, std::stoi(item), seconds), frames.size());
    std::printf("%8d %9.2f %9.1f %9.1f %9zu %7d\n", r["clients"].get<int>(),
                r["requests_per_s"].get<double>(), r["p50_ms"].get<double>(),
                r["p99_ms"].get<double>(), r["requests"].get<std::size_t>(),
                r["errors"].get<int>());
    std::printf("         profile p50: %s\n", r["profile_p50_ms"].dump().c_str());
    runs.push_back(r);
  }
  if (runs.size() > 1) {
    const double base = runs.front()["requests_per_s"].get<double>();
    for (auto& r : runs)
      r["throughput_ratio"] = base > 0 ? r["requests_per_s"].get<double>() / base : 0;
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << nlohmann::json{{"target", target},
                          {"frames", frame_files},
                          {"instances", instances},
                          {"runs", runs}}
               .dump(1)
        << "\n";
  }
  return 0;
}
