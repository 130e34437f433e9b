#pragma once
// Everything affordanced is configured with, as plain values. config/config_loader.h fills it
// from YAML and flags; core's structs are embedded as they are, so the core stays free of YAML.
// Every part validates itself (Validate(), or core::ValidateLearnerConfig), naming a bad field by
// its key in the configuration file; config::ValidateDaemonConfig composes them.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/fusion/view_fusion.h"
#include "core/learning/learner.h"
#include "core/learning/open_set.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/scene.h"
#include "core/status.h"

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
  int max_concurrent_per_peer = 0;  // admitted calls per client host; beyond -> RESOURCE_EXHAUSTED
                                    // (0 = no per-peer limit; GetStatus is never counted)
  // Plaintext listener (server/connection_gate.h): open connections at most (0 = the descriptor
  // limit less a reserve), a connection silent this long after connecting is closed, and gRPC
  // closes connections idle (no call) for connection_idle_ms.
  int max_connections = 0;
  int connection_silent_timeout_ms = 10'000;
  int connection_idle_ms = 300'000;
  core::Status Validate() const;  // "limits.<key>: why"
};

// Authentication and transport security. Tokens are read from files only (never flags): the keys
// below, else systemd's $CREDENTIALS_DIRECTORY/{write_token,read_token} (LoadCredential=).
// SIGHUP re-reads the token files.
struct SecurityConfig {
  std::string write_token_file;    // Teach, Forget, Backup, other mutating/admin calls
  std::string read_token_file;     // Classify*, List*, Get*; the write token also grants read
  std::string tls_cert_file;       // PEM server certificate chain; empty = plaintext
  std::string tls_key_file;        // PEM private key of tls_cert_file
  std::string tls_client_ca_file;  // PEM CA: clients must present a certificate it signed (mTLS)
  // The role table: what each token grants, of read (classify uploads, list, get), write
  // (teach, forget, backup) and capture (anything that reads the Kinect).
  std::vector<std::string> read_token_rights = {"read"};
  std::vector<std::string> write_token_rights = {"read", "write", "capture"};
  core::Status Validate() const;  // "security.<key>: why" (the files are read at start-up)
};

// Prometheus text exposition over HTTP/1.0 (GET /metrics).
struct MetricsConfig {
  std::string listen = "127.0.0.1:9464";  // HOST:PORT; empty disables
  core::Status Validate() const;          // "metrics.listen: why"
};

// The daemon's Kinect (capture::FreenectSource), opened on first use.
struct CaptureConfig {
  bool enabled = true;  // false: Kinect requests get FAILED_PRECONDITION without touching USB
  int device_index = 0;
  bool with_rgb = true;             // also stream colour (the PCD then carries rgb)
  int frames = 1;                   // frames averaged per capture unless the request says otherwise
  int max_frames = 30;              // requests asking for more get INVALID_ARGUMENT
  int frame_timeout_ms = 2000;      // per frame; then UNAVAILABLE
  int max_wait_ms = 10000;          // waiting for another capture; then RESOURCE_EXHAUSTED
  float min_valid_fraction = 0.5f;  // averaging: a pixel needs a reading in this share of frames
  core::CameraIntrinsics intrinsics = core::CameraIntrinsics::KinectV1();
  core::Status Validate() const;  // "capture.<key>: why"
};

// The review queue: the most recent uncertain answers, kept in the store for an operator to
// label (`affordance review`, the ListReviews / ResolveReview calls).
struct ReviewConfig {
  bool enabled = true;
  int max_entries = 50;               // the oldest goes first beyond either bound
  std::size_t max_bytes = 16u << 20;  // encoded clouds and answers together
  double confidence_below = 0.5;      // kept: answered unknown, or confidence below this
  core::Status Validate() const;      // "review.<key>: why"
};

struct DaemonConfig {
  std::string listen = "127.0.0.1:50051";
  std::string store_path = "affordance.db";
  std::string seed_manifest;  // CSV file,label taught (force_store) when the store is empty
  // Backup RPCs write here only, under names the daemon picks; empty = "backups" beside the store.
  std::string backup_directory;
  int server_threads = 8;  // gRPC sync server thread cap; at least max_concurrent_requests + 16
  std::string log_level = "info";  // trace | debug | info | warn | error | critical | off
  Limits limits;
  SecurityConfig security;
  MetricsConfig metrics;
  core::PipelineConfig pipeline;
  core::LearnerConfig learner;
  core::SceneConfig scene;        // ClassifyScene's segmentation
  core::ViewFusionConfig fusion;  // Classify/Teach with several views of one object
  CaptureConfig capture;
  core::OpenSetConfig open_set;  // `unknown` answers and their thresholds
  ReviewConfig review;
};

}  // namespace affordance::server
