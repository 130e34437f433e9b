#pragma once
// The throwaway PostgreSQL 15 server of scripts/pg-sandbox for the store cases: started in a
// temporary directory (fsync on, Unix socket only, as nobody under root), stopped by the case.
#include <string>
#include <vector>

#include "bench/bench_util.h"

namespace affordance::bench {

// Starts the server in `server_dir` (initdb when new) and creates `database` when missing;
// returns its store URI, "" when PostgreSQL 15 is not installed or the start failed.
std::string StartPgSandbox(const std::string& server_dir, const std::string& database);
void StopPgSandbox(const std::string& server_dir);

// A case of PostgreSQL (ours) against SQLite (the baseline) from per-call samples in ms: the p50s
// as the times, the p99s and the sample count beside them.
CaseResult PostgresAgainstSqlite(std::string name, const std::vector<double>& postgres_ms,
                                 const std::vector<double>& sqlite_ms);

}  // namespace affordance::bench
