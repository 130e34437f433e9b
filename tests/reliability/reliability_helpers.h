#pragma once
// Helpers of the reliability suites beside the one daemon harness (testing::Daemon,
// tests/server/daemon_process.h): sanitizer detection, deadlines, hostile-client tools.
#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "../server/daemon_process.h"
#include "affordance/v1/affordance.grpc.pb.h"
#include "client/credentials.h"

namespace affordance::testing {

// True in an AddressSanitizer build (-DAFFORDANCE_SANITIZE=ON, GCC or clang): suites whose
// measurement or tooling ASan changes (RSS, LD_PRELOAD wrappers) adapt (docs/RELIABILITY.md).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

std::unique_ptr<grpc::ClientContext> Deadline(int seconds = 60);

// Hostile-client helpers (hostile_test, soak):
// health over a connection of its own (gRPC would otherwise reuse a pooled one, and a listener
// that stopped accepting would go unnoticed): "SERVING", "NOT_SERVING" or "ERROR_<code>".
std::string FreshHealth(const std::string& address, int deadline_s = 3);
// A plain TCP connection to 127.0.0.1:port that sends nothing; -1 when it fails.
int ConnectRaw(int port);
// The port of "HOST:PORT".
int PortOf(const std::string& address);
// The peak resident set (VmHWM) of a process, in KiB; -1 when unknown.
long PeakRssKb(pid_t pid);
// A 174-byte binary_compressed PCD declaring 5 M points whose payload is one byte.
std::string CompressedBombPcd();
// The sample clouds of tests/data/osd_sample (file bytes), for Teach and Classify.
std::vector<std::string> SampleClouds();
grpc::Status TeachBytes(v1::Affordance::Stub& stub, const std::string& bytes,
                        const std::string& label, v1::TeachResponse* response);
// Every instance id, through ListInstances pages.
std::vector<std::int64_t> ListIds(v1::Affordance::Stub& stub, grpc::Status* status);

}  // namespace affordance::testing
