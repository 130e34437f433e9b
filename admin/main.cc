// affordance-admin: offline maintenance of a knowledge base (a SQLite file or a postgresql://
// URI; a URI's password is never printed).
//   affordance-admin verify --store STORE        full integrity check; exit 0 clean, 1 a finding,
//                                                2 usage, 5 no such store
//   affordance-admin migrate --from A --to B     copies a base into an empty store and verifies
//                                                the copy; exit 0 copied, 1 refused or a
//                                                difference, 2 usage, 5 no such source
#include <CLI/CLI.hpp>
#include <cstdio>

#include "admin/migrate.h"
#include "admin/verify.h"
#include "core/util/printable.h"
#include "storage/postgres_locator.h"

namespace {

constexpr int kExitOk = 0, kExitFinding = 1, kExitUsage = 2, kExitNotFound = 5;

std::string Shown(const std::string& locator) {
  return affordance::core::Printable(affordance::storage::RedactLocator(locator), 1024);
}

int Fail(const std::string& locator, const affordance::core::Status& status) {
  std::fprintf(stderr, "affordance-admin: %s: %s\n", Shown(locator).c_str(),
               affordance::core::Printable(status.ToString(), 1024).c_str());
  return status.code() == affordance::core::StatusCode::kNotFound ? kExitNotFound : kExitFinding;
}

int RunVerify(const std::string& store) {
  auto report = affordance::admin::VerifyStore(store);
  if (!report.ok()) return Fail(store, report.status());
  std::printf("%s: OK, schema v%d, %lld instances\n", Shown(store).c_str(), report->schema_version,
              static_cast<long long>(report->instances));
  for (const auto& [label, count] : report->labels) {
    std::printf("  %-24s %d\n", affordance::core::Printable(label, 64).c_str(), count);
  }
  return kExitOk;
}

int RunMigrate(const std::string& from, const std::string& to) {
  auto report = affordance::admin::MigrateStore(from, to);
  if (!report.ok()) return Fail(from + " -> " + to, report.status());
  std::printf(
      "%s -> %s: copied and verified %lld instances, %lld taught clouds, %zu markers, learner "
      "state\n",
      Shown(report->from).c_str(), Shown(report->to).c_str(),
      static_cast<long long>(report->instances), static_cast<long long>(report->taught_clouds),
      report->markers);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("affordance-admin: offline maintenance of an affordance knowledge base");
  app.require_subcommand(1);
  std::string store_path, from, to;
  auto* verify = app.add_subcommand(
      "verify", "full integrity check: SQLite pages, every checksum, every blob decoded");
  verify->add_option("--store", store_path, "knowledge base file or postgresql:// URI")->required();
  auto* migrate = app.add_subcommand(
      "migrate", "copy a knowledge base into an empty store (SQLite or PostgreSQL), verified");
  migrate->add_option("--from", from, "source: file or postgresql:// URI (read only)")->required();
  migrate->add_option("--to", to, "target: file or postgresql:// URI (must be empty)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (migrate->parsed()) return RunMigrate(from, to);
  return RunVerify(store_path);
}
