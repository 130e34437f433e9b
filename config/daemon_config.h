#pragma once
// Everything affordanced is configured with, as plain values. config/config_loader.h fills it
// from YAML and flags; core's structs are embedded as they are, so the core stays free of YAML.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"

namespace affordance::server {

struct Limits {
  // Largest accepted cloud upload (file bytes or raw floats * 4); beyond -> RESOURCE_EXHAUSTED.
  // The gRPC receive limit is set a little above it so the daemon can answer with a clear message.
  std::size_t max_cloud_bytes = 64u << 20;
  std::size_t max_points = 5'000'000;  // decoded WIDTH*HEIGHT bound
  int max_concurrent_requests = 8;     // in-flight calls beyond -> RESOURCE_EXHAUSTED
  int max_labels = 16;                 // per Teach
  int max_label_length = 64;           // bytes; labels are [A-Za-z0-9_.:-]+
  int shutdown_grace_s = 5;            // SIGTERM: in-flight calls get this long, then cancelled
};

struct DaemonConfig {
  std::string listen = "127.0.0.1:50051";
  std::string store_path = "affordance.db";
  std::string seed_manifest;       // CSV file,label taught (force_store) when the store is empty
  int server_threads = 8;          // gRPC sync server thread cap (ResourceQuota)
  std::string log_level = "info";  // trace | debug | info | warn | error | critical | off
  Limits limits;
  core::PipelineConfig pipeline;
  core::LearnerConfig learner;
};

}  // namespace affordance::server
