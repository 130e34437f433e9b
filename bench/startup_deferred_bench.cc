// (h) startup_deferred: the daemon's start-up against a base of 100 000 instances (quick: 1 000;
// --max-instances caps) on each backend, SQLite and PostgreSQL, same instances, same run.
// Ours: what KnowledgeEngine::Load does for the default cascade (and every similarity but ICP):
// Open, LoadAllWithoutClouds (metadata, labels, primitives and descriptors read, checked and
// decoded; the cloud blobs left in the store), LoadLearnerState and Learner::Add of every
// instance: the daemon serves from there. Then, timed apart, what its background thread does:
// LoadClouds in pages of 1 000 and AttachCloud. Baseline: the full decode before serving
// (LoadAll, then the same Add), the path of an ICP configuration.
// Each start-up runs in a child process (fork) so that its resident memory is its own: RSS
// growth (VmRSS) at serving and after the clouds. Classify p50 (default cascade) at serving
// proves the base answers without its clouds. The instances are synthetic: bench/knowledge_base.h's
// jittered copies of the mOSD objects, written once per backend with Import (one transaction,
// durable=false: the write is not what is timed). PostgreSQL: scripts/pg-sandbox's server.
#include <malloc.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/knowledge_base.h"
#include "bench/pg_sandbox.h"
#include "core/learning/learner.h"
#include "storage/knowledge_store.h"

namespace affordance::bench {
namespace {

// What a child reports through its pipe (plain data).
struct StartFigures {
  bool ok = false;
  char error[256] = {0};
  double serve_ms = 0, open_ms = 0, load_ms = 0, add_ms = 0;
  double clouds_ms = 0;  // ours: the background read and attach of every cloud
  double rss_serving_mb = 0, rss_clouds_mb = 0;
  double classify_p50_ms = 0;
  double cloud_points = 0;  // every cloud's points once loaded (the same in both)
  double instances = 0;
};

void Fail(StartFigures* f, const core::Status& status) {
  std::snprintf(f->error, sizeof f->error, "%s", status.ToString().c_str());
}

// One start-up of the daemon's learner from `locator`, deferring the clouds or not.
StartFigures StartUp(const std::string& locator, bool defer_clouds, const KnowledgeBasePool& pool) {
  StartFigures f;
  const double rss_before = ResidentBytes();
  const double start = NowMs();
  storage::StoreOptions as_the_daemon;
  as_the_daemon.check_while_loading = true;
  auto store = storage::KnowledgeStore::Open(locator, as_the_daemon);
  if (!store.ok()) return Fail(&f, store.status()), f;
  f.open_ms = NowMs() - start;
  double t = NowMs();
  auto stored = defer_clouds ? (*store)->LoadAllWithoutClouds() : (*store)->LoadAll();
  auto state = (*store)->LoadLearnerState();
  if (!stored.ok() || !state.ok())
    return Fail(&f, stored.ok() ? state.status() : stored.status()), f;
  f.load_ms = NowMs() - t;
  t = NowMs();
  core::Learner learner{core::LearnerConfig{}};
  for (storage::StoredInstance& s : *stored) learner.Add(std::move(s.instance));
  learner.RestoreState(state->class_counts, state->taught);
  stored->clear();
  stored->shrink_to_fit();
  f.add_ms = NowMs() - t;
  f.serve_ms = NowMs() - start;
  f.instances = static_cast<double>(learner.size());
  f.rss_serving_mb = (ResidentBytes() - rss_before) / 1e6;
  std::vector<double> ms;
  for (const core::Representation& q : pool.queries) {
    const double q_start = NowMs();
    auto c = learner.Classify(q);
    ms.push_back(NowMs() - q_start);
    if (!c.ok()) return Fail(&f, c.status()), f;
  }
  f.classify_p50_ms = Percentile(ms, 0.5);
  if (defer_clouds) {
    t = NowMs();
    for (core::InstanceId after = 0;;) {
      auto page = (*store)->LoadClouds(after, 1000);
      if (!page.ok()) return Fail(&f, page.status()), f;
      if (page->empty()) break;
      after = page->back().first;
      for (auto& [id, cloud] : *page) learner.AttachCloud(id, std::move(cloud));
    }
    f.clouds_ms = NowMs() - t;
  }
  f.rss_clouds_mb = (ResidentBytes() - rss_before) / 1e6;
  for (const auto& instance : learner.instances()) {
    f.cloud_points += static_cast<double>(instance->representation.cloud.size());
  }
  f.ok = true;
  return f;
}

// StartUp in a child process; its figures through a pipe.
StartFigures StartUpInChild(const std::string& locator, bool defer_clouds,
                            const KnowledgeBasePool& pool) {
  StartFigures f;
  int fds[2];
  if (::pipe(fds) != 0) return Fail(&f, core::Internal("pipe failed")), f;
  const pid_t child = ::fork();
  if (child < 0) return Fail(&f, core::Internal("fork failed")), f;
  if (child == 0) {
    ::close(fds[0]);
    const StartFigures figures = StartUp(locator, defer_clouds, pool);
    const bool written = ::write(fds[1], &figures, sizeof figures) == sizeof figures;
    ::_exit(written ? 0 : 1);
  }
  ::close(fds[1]);
  const bool read = ::read(fds[0], &f, sizeof f) == sizeof f;
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!read) Fail(&f, core::Internal("the start-up process died"));
  return f;
}

// Writes n synthetic instances (the same for every backend) into a new store at `locator`; with
// empty clouds when !with_clouds (a base too large to hold with its clouds in this process).
core::Status WriteBase(const std::string& locator, const KnowledgeBasePool& pool, std::size_t n,
                       bool with_clouds = true) {
  storage::StoreOptions bulk;
  bulk.durable = false;
  AFF_ASSIGN_OR_RETURN(auto store, storage::KnowledgeStore::Open(locator, bulk));
  storage::StoreSnapshot snapshot;
  std::mt19937 rng(7 + n);
  for (std::size_t i = 0; i < n; ++i) {
    storage::StoredInstance s;
    s.instance = PoolInstance(pool, i, &rng, with_clouds);
    s.metadata.name = s.instance.labels.front() + "-" + std::to_string(i);
    s.metadata.created_unix_ms = 1;
    ++snapshot.state.class_counts[s.instance.labels];
    ++snapshot.state.taught;
    snapshot.last_assigned_id = s.instance.id;
    snapshot.instances.push_back(std::move(s));
  }
  AFF_RETURN_IF_ERROR(store->Import(snapshot));
  snapshot = {};
  ::malloc_trim(0);
  return core::Status::Ok();
}

}  // namespace

void StartupDeferredCase(const Options& options, std::vector<CaseResult>* results,
                         std::vector<std::string>* notes) {
  std::size_t n = options.quick ? 1000 : 100000;
  if (options.max_instances) n = std::min(n, options.max_instances);
  std::string why;
  const KnowledgeBasePool& pool =
      SharedPool(options, options.quick ? 120 : 600, options.quick ? 5 : 20, &why);
  if (pool.described.empty()) {
    notes->push_back("startup_deferred: skipped (" + why + ")");
    return;
  }
  std::string templ =
      (std::filesystem::temp_directory_path() / "affordance-deferred-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    notes->push_back("startup_deferred: skipped (cannot create a temporary directory)");
    return;
  }
  const std::string server_dir = templ + "-pg";  // beside it: under root, nobody must reach it
  std::vector<std::pair<std::string, std::string>> backends = {{"sqlite", templ + "/kb.db"}};
  const std::string uri = StartPgSandbox(server_dir, "deferred_" + std::to_string(n));
  if (uri.empty()) {
    notes->push_back("startup_deferred: postgresql skipped (scripts/pg-sandbox failed)");
  } else {
    backends.emplace_back("postgresql", uri);
  }
  const int repeats = n <= 1000 ? options.repeats() : 2;
  std::map<std::string, double> serve_ms;
  for (const auto& [backend, locator] : backends) {
    const double write_start = NowMs();
    const core::Status written = WriteBase(locator, pool, n);
    const double write_ms = NowMs() - write_start;
    if (!written.ok()) {
      notes->push_back("startup_deferred: " + backend + ": write: " + written.ToString());
      continue;
    }
    std::vector<double> ours_ms, baseline_ms;
    StartFigures ours, baseline;
    for (int r = 0; r < repeats; ++r) {  // alternating, so that caches favour neither
      baseline = StartUpInChild(locator, /*defer_clouds=*/false, pool);
      ours = StartUpInChild(locator, /*defer_clouds=*/true, pool);
      if (!baseline.ok || !ours.ok) break;
      baseline_ms.push_back(baseline.serve_ms);
      ours_ms.push_back(ours.serve_ms);
    }
    if (!baseline.ok || !ours.ok) {
      notes->push_back("startup_deferred: " + backend + ": " + baseline.error + " " + ours.error);
      continue;
    }
    CaseResult row;
    row.name = "startup_deferred/" + backend + "/" + std::to_string(n);
    row.ours_ms = Median(ours_ms);
    row.baseline_ms = Median(baseline_ms);
    serve_ms[backend] = row.ours_ms;
    row.extra = {{"baseline", "full_decode"},
                 {"synthetic", true},
                 {"instances", ours.instances},
                 {"repeats", repeats},
                 {"open_ms", ours.open_ms},
                 {"load_without_clouds_ms", ours.load_ms},
                 {"add_ms", ours.add_ms},
                 {"baseline_load_all_ms", baseline.load_ms},
                 {"clouds_background_ms", ours.clouds_ms},
                 {"rss_at_serving_mb", ours.rss_serving_mb},
                 {"baseline_rss_at_serving_mb", baseline.rss_serving_mb},
                 {"rss_after_clouds_mb", ours.rss_clouds_mb},
                 {"classify_p50_at_serving_ms", ours.classify_p50_ms},
                 {"baseline_classify_p50_ms", baseline.classify_p50_ms},
                 {"clouds_equal", ours.cloud_points == baseline.cloud_points},
                 {"write_ms", write_ms}};
    results->push_back(row);
  }
  if (serve_ms.size() == 2) {
    CaseResult row;
    row.name = "startup_deferred_backends/" + std::to_string(n);
    row.ours_ms = serve_ms["postgresql"];
    row.baseline_ms = serve_ms["sqlite"];
    row.extra = {{"baseline", "sqlite"}, {"ours_store", "PostgreSQL 15 (pg-sandbox, fsync on)"}};
    results->push_back(row);
  }
  if (!uri.empty()) StopPgSandbox(server_dir);
  std::error_code ignored;
  std::filesystem::remove_all(templ, ignored);
  std::filesystem::remove_all(server_dir, ignored);
}

// startup_scale/N: the daemon's start-up (SQLite, the deferred path above) at 100 000 and
// 1 000 000 instances (--max-instances caps), the instances written without their clouds: a
// million with clouds would not fit this machine's share of memory, and the deferred start-up
// reads no cloud before serving (its background cloud read is the part left out). No baseline
// start-up is run (without clouds the full decode is the same work); "baseline_ms" is the 100 000
// figure scaled linearly to N, so the ratio says how far from linear the start-up grows.
void StartupScaleCase(const Options& options, std::vector<CaseResult>* results,
                      std::vector<std::string>* notes) {
  std::string why;
  const KnowledgeBasePool& pool =
      SharedPool(options, options.quick ? 120 : 600, options.quick ? 5 : 20, &why);
  if (pool.described.empty()) {
    notes->push_back("startup_scale: skipped (" + why + ")");
    return;
  }
  std::string templ = (std::filesystem::temp_directory_path() / "affordance-scale-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    notes->push_back("startup_scale: skipped (cannot create a temporary directory)");
    return;
  }
  double first_ms_per_instance = 0;
  for (std::size_t n : options.quick ? std::vector<std::size_t>{1000, 10000}
                                     : std::vector<std::size_t>{100000, 1000000}) {
    if (options.max_instances && n > options.max_instances) continue;
    const std::string locator = templ + "/kb-" + std::to_string(n) + ".db";
    const double write_start = NowMs();
    const core::Status written = WriteBase(locator, pool, n, /*with_clouds=*/false);
    const double write_ms = NowMs() - write_start;
    if (!written.ok()) {
      notes->push_back("startup_scale: write: " + written.ToString());
      break;
    }
    std::error_code size_error;
    const double file_mb = std::filesystem::file_size(locator, size_error) / 1e6;
    std::vector<double> serve;
    StartFigures f;
    for (int r = 0; r < 2; ++r) {
      f = StartUpInChild(locator, /*defer_clouds=*/true, pool);
      if (!f.ok) break;
      serve.push_back(f.serve_ms);
    }
    std::filesystem::remove(locator, size_error);
    if (!f.ok) {
      notes->push_back(std::string("startup_scale: ") + f.error);
      break;
    }
    CaseResult row;
    row.name = "startup_scale/" + std::to_string(n);
    row.ours_ms = Median(serve);
    if (first_ms_per_instance == 0) first_ms_per_instance = row.ours_ms / n;
    row.baseline_ms = first_ms_per_instance * n;
    row.extra = {{"baseline", "linear_from_smallest"},
                 {"synthetic", true},
                 {"clouds", false},
                 {"instances", f.instances},
                 {"repeats", serve.size()},
                 {"open_ms", f.open_ms},
                 {"load_without_clouds_ms", f.load_ms},
                 {"add_ms", f.add_ms},
                 {"rss_at_serving_mb", f.rss_serving_mb},
                 {"classify_p50_at_serving_ms", f.classify_p50_ms},
                 {"file_mb", file_mb},
                 {"write_ms", write_ms}};
    results->push_back(row);
  }
  std::error_code ignored;
  std::filesystem::remove_all(templ, ignored);
}

}  // namespace affordance::bench
