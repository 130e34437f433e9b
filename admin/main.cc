// affordance-admin: offline maintenance of a knowledge base file.
//   affordance-admin verify --store PATH   full integrity check; exit 0 clean, 1 a finding,
//                                          2 usage, 5 no such store
#include <CLI/CLI.hpp>
#include <cstdio>

#include "admin/verify.h"
#include "core/util/printable.h"

namespace {

constexpr int kExitOk = 0, kExitFinding = 1, kExitUsage = 2, kExitNotFound = 5;

int RunVerify(const std::string& store_path) {
  auto report = affordance::admin::VerifyStore(store_path);
  if (!report.ok()) {
    std::fprintf(stderr, "affordance-admin: %s: %s\n",
                 affordance::core::Printable(store_path, 1024).c_str(),
                 affordance::core::Printable(report.status().ToString(), 1024).c_str());
    return report.status().code() == affordance::core::StatusCode::kNotFound ? kExitNotFound
                                                                             : kExitFinding;
  }
  std::printf("%s: OK, schema v%d, %lld instances\n",
              affordance::core::Printable(store_path, 1024).c_str(), report->schema_version,
              static_cast<long long>(report->instances));
  for (const auto& [label, count] : report->labels) {
    std::printf("  %-24s %d\n", affordance::core::Printable(label, 64).c_str(), count);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("affordance-admin: offline maintenance of an affordance knowledge base");
  app.require_subcommand(1);
  std::string store_path;
  auto* verify = app.add_subcommand(
      "verify", "full integrity check: SQLite pages, every checksum, every blob decoded");
  verify->add_option("--store", store_path, "knowledge base file")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return RunVerify(store_path);
}
