// (i) engine_backends: Teach and Classify through engine::KnowledgeEngine (the daemon's engine,
// without gRPC) on each backend, same objects, same run. Ours: a PostgreSQL 15 base
// (scripts/pg-sandbox, fsync on); baseline: the SQLite file (synchronous=FULL). Teach = describe
// the raw cloud, plan (k-NN: every object stored), the durable commit and the calibration saved
// beside it, as a Teach RPC does; its p50/p99 over the mOSD learn objects (../shared/data, the
// first 4 held out; quick: 20 objects). Classify = describe and classify each held-out object
// (5 rounds) against that base, from memory on both backends. Real clouds, no synthetic data.
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "bench/knowledge_base.h"
#include "bench/pg_sandbox.h"
#include "engine/knowledge_engine.h"
#include "storage/knowledge_store.h"

namespace affordance::bench {
namespace {

struct EngineFigures {
  std::string error;
  std::vector<double> teach_ms, classify_ms;
};

core::Cloud AsCloud(const core::Points& points) {
  core::Cloud cloud;
  cloud.points = points;
  cloud.width = static_cast<std::uint32_t>(points.size());
  return cloud;
}

EngineFigures Measure(const std::string& locator, const std::vector<std::string>& files,
                      const std::vector<core::Points>& objects, std::size_t held_out) {
  EngineFigures f;
  server::DaemonConfig config;
  config.store_path = locator;
  auto store = storage::KnowledgeStore::Open(locator);
  if (!store.ok()) {
    f.error = store.status().ToString();
    return f;
  }
  engine::KnowledgeEngine engine(config, std::move(store).value());
  const core::Status loaded = engine.Load();
  if (!loaded.ok()) {
    f.error = loaded.ToString();
    return f;
  }
  engine.SetServing();
  for (std::size_t i = held_out; i < objects.size(); ++i) {
    engine::TeachInput input;
    input.cloud = AsCloud(objects[i]);
    input.labels = {std::filesystem::path(files[i]).stem().string()};
    const double start = NowMs();
    auto taught = engine.Teach(std::move(input), {});
    f.teach_ms.push_back(NowMs() - start);
    if (!taught.ok()) {
      f.error = taught.status().ToString();
      return f;
    }
  }
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < held_out; ++i) {
      engine::ClassifyInput input;
      input.cloud = AsCloud(objects[i]);
      const double start = NowMs();
      auto answer = engine.Classify(std::move(input), {});
      f.classify_ms.push_back(NowMs() - start);
      if (!answer.ok()) {
        f.error = answer.status().ToString();
        return f;
      }
    }
  }
  engine.Close();
  return f;
}

}  // namespace

void EngineBackendsCase(const Options& options, std::vector<CaseResult>* results,
                        std::vector<std::string>* notes) {
  constexpr std::size_t kHeldOut = 4;
  std::vector<std::string> files = PcdFilesIn(options.data_dir + "/osd/learn/objects/");
  if (options.quick && files.size() > 20) files.resize(20);
  std::vector<core::Points> objects;
  for (const std::string& file : files) objects.push_back(LoadPcdPoints(file));
  if (objects.size() <= kHeldOut) {
    notes->push_back("engine_backends: skipped (no mOSD objects in " + options.data_dir +
                     "/osd/learn/objects/)");
    return;
  }
  std::string templ =
      (std::filesystem::temp_directory_path() / "affordance-engine-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    notes->push_back("engine_backends: skipped (cannot create a temporary directory)");
    return;
  }
  const std::string server_dir = templ + "-pg";  // beside it: under root, nobody must reach it
  const std::string uri = StartPgSandbox(server_dir, "engine_bench");
  if (uri.empty()) {
    notes->push_back("engine_backends: skipped (no PostgreSQL 15: scripts/pg-sandbox failed)");
  } else {
    const EngineFigures sqlite = Measure(templ + "/kb.db", files, objects, kHeldOut);
    const EngineFigures postgres = Measure(uri, files, objects, kHeldOut);
    if (!sqlite.error.empty() || !postgres.error.empty()) {
      notes->push_back("engine_backends: " + sqlite.error + " " + postgres.error);
    } else {
      const struct {
        const char* name;
        const std::vector<double>& ours;
        const std::vector<double>& baseline;
      } rows[] = {{"engine_teach_p50", postgres.teach_ms, sqlite.teach_ms},
                  {"engine_classify_p50", postgres.classify_ms, sqlite.classify_ms}};
      for (const auto& r : rows)
        results->push_back(PostgresAgainstSqlite(
            std::string(r.name) + "/" + std::to_string(objects.size() - kHeldOut), r.ours,
            r.baseline));
    }
    StopPgSandbox(server_dir);
  }
  std::error_code ignored;
  std::filesystem::remove_all(templ, ignored);
  std::filesystem::remove_all(server_dir, ignored);
}

}  // namespace affordance::bench
