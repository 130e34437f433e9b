#include "bench/pg_sandbox.h"

#include <stdio.h>

#include "bench/knowledge_base.h"

namespace affordance::bench {
namespace {

// The first line a shell command prints ("" on failure).
std::string FirstLine(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  char line[1024] = {0};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int rc = ::pclose(pipe);
  std::string text = read && rc == 0 ? line : "";
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::string Sandbox() { return std::string(AFFORDANCE_SOURCE_DIR) + "/scripts/pg-sandbox"; }

}  // namespace

std::string StartPgSandbox(const std::string& server_dir, const std::string& database) {
  return FirstLine(Sandbox() + " start " + server_dir + " " + database);
}

void StopPgSandbox(const std::string& server_dir) {
  FirstLine(Sandbox() + " stop " + server_dir + " >/dev/null 2>&1; echo");
}

CaseResult PostgresAgainstSqlite(std::string name, const std::vector<double>& postgres_ms,
                                 const std::vector<double>& sqlite_ms) {
  CaseResult row;
  row.name = std::move(name);
  row.ours_ms = Percentile(postgres_ms, 0.5);
  row.baseline_ms = Percentile(sqlite_ms, 0.5);
  row.extra = {{"baseline", "sqlite"},
               {"ours_store", "PostgreSQL 15 (pg-sandbox, fsync on)"},
               {"baseline_store", "SQLite file (synchronous=FULL)"},
               {"ours_p99_ms", Percentile(postgres_ms, 0.99)},
               {"baseline_p99_ms", Percentile(sqlite_ms, 0.99)},
               {"samples", postgres_ms.size()}};
  return row;
}

}  // namespace affordance::bench
