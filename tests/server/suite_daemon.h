#pragma once
// One real daemon for a whole test suite, driven through the CLI: a suite derives from
// SuiteDaemonTest<itself> and starts the daemon in its SetUpTestSuite (StartSuiteDaemon); every
// deriving suite has its own daemon (the statics are per Suite).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon_process.h"

namespace affordance::testing {

template <typename Suite>
class SuiteDaemonTest : public ::testing::Test {
 protected:
  static void StartSuiteDaemon(const std::string& config_yaml) {
    dir_ = new TempDir();
    daemon_ = new Daemon(dir_->path(), config_yaml);
    daemon_->Start();
    ASSERT_TRUE(daemon_->WaitServing()) << daemon_->log();
  }
  static void TearDownTestSuite() {
    delete daemon_;
    daemon_ = nullptr;
    delete dir_;
    dir_ = nullptr;
  }
  static CommandResult Cli(const std::vector<std::string>& args) { return daemon_->Cli(args); }
  static nlohmann::json JsonOf(const CommandResult& r) {
    nlohmann::json parsed = nlohmann::json::parse(r.out, nullptr, false);
    EXPECT_FALSE(parsed.is_discarded()) << "not JSON: " << r.out << r.err;
    return parsed;
  }
  static inline TempDir* dir_ = nullptr;
  static inline Daemon* daemon_ = nullptr;
};

}  // namespace affordance::testing
