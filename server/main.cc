// affordanced: the affordance daemon. See server/daemon.h and config/affordanced.yaml.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>
#include <spdlog/version.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>

#include "buildinfo/version_text.h"
#include "config/config_loader.h"
#include "server/daemon.h"
#include "server/startup_check.h"

namespace {

// True when stderr is the journal stream systemd connected ($JOURNAL_STREAM = "DEV:INODE" of
// stderr), so that structured journal entries replace the plain stderr lines.
bool StderrIsJournal() {
  const char* stream = std::getenv("JOURNAL_STREAM");
  struct stat st;
  if (!stream || fstat(STDERR_FILENO, &st) != 0) return false;
  return std::string(stream) == std::to_string(static_cast<unsigned long long>(st.st_dev)) + ":" +
                                    std::to_string(static_cast<unsigned long long>(st.st_ino));
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread exists, so that only the signal thread receives SIGTERM/SIGINT.
  affordance::server::BlockTerminationSignals();

  CLI::App app("affordanced: instance-based affordance learning daemon (gRPC)");
  std::string config_path, listen, store, seed_manifest, log_level;
  bool check_config = false;
  app.add_option("--config", config_path, "YAML configuration file")->check(CLI::ExistingFile);
  app.add_option("--listen", listen, "HOST:PORT to listen on (overrides the file)");
  app.add_option("--store", store,
                 "knowledge base: a SQLite file, or a postgresql:// URI (overrides the file)");
  app.add_option("--seed-manifest", seed_manifest,
                 "CSV file,label taught when the store is empty (overrides the file)");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off");
  app.add_flag("--check-config", check_config,
               "run the start-up checks (configuration, token and TLS files, store location, "
               "seed manifest and its clouds) and exit 0/1 without serving");
  app.set_version_flag("--version", [] {
    return affordance::buildinfo::VersionText(
        "affordanced",
        {std::string("SQLite ") + sqlite3_libversion(),
         "spdlog " + std::to_string(SPDLOG_VER_MAJOR) + "." + std::to_string(SPDLOG_VER_MINOR) +
             "." + std::to_string(SPDLOG_VER_PATCH)});
  });
  app.footer(
      "Examples:\n"
      "  affordanced --config config/affordanced.yaml --check-config\n"
      "  affordanced --config /etc/affordance/affordanced.yaml --listen 0.0.0.0:50051\n"
      "  affordanced --store /tmp/kb.db --seed-manifest tests/data/osd_sample/manifest.csv\n"
      "Exit codes: 0 clean shutdown (or configuration OK), 1 start-up failed, 2 usage.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (StderrIsJournal()) {
    // The journal stamps time, priority and unit itself; one sink only, no stderr duplicate.
    spdlog::set_default_logger(spdlog::systemd_logger_mt("affordanced", "affordanced"));
    spdlog::set_pattern("%v");
  } else {
    spdlog::set_default_logger(spdlog::stderr_color_mt("affordanced"));
    spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%l] %v");
  }

  affordance::server::DaemonConfig config;
  if (!config_path.empty()) {
    auto loaded = affordance::config::LoadDaemonConfigFile(config_path);
    if (!loaded.ok()) {
      std::cerr << "affordanced: " << loaded.status().message() << "\n";
      return 1;
    }
    config = std::move(loaded).value();
  }
  if (!listen.empty()) config.listen = listen;
  if (!store.empty()) config.store_path = store;
  if (!seed_manifest.empty()) config.seed_manifest = seed_manifest;
  if (!log_level.empty()) config.log_level = log_level;
  // The same checks whether serving or only checking: a file --check-config accepts starts.
  affordance::core::Status valid =
      affordance::server::CheckStartup(config, std::getenv("CREDENTIALS_DIRECTORY"));
  if (!valid.ok()) {
    std::cerr << "affordanced: " << (config_path.empty() ? "" : config_path + ": ")
              << valid.message() << "\n";
    return 1;
  }
  const std::vector<std::string> warnings = affordance::config::DaemonConfigWarnings(config);
  if (check_config) {
    for (const std::string& warning : warnings) std::cerr << "warning: " << warning << "\n";
    std::cout << "configuration OK" << (warnings.empty() ? "" : " (with warnings)") << "\n";
    return 0;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  for (const std::string& warning : warnings) spdlog::warn("{}", warning);
  return affordance::server::RunDaemon(config);
}
