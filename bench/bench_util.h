#pragma once
// Shared by the bench cases: a case record, medians of repeated timings, options.
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace affordance::bench {

struct Options {
  bool quick = false;
  std::string data_dir;  // ../shared/data by default; cases skip when it does not exist
  std::string only;      // --only: run the cases whose name contains it (all when empty)
  std::size_t max_instances =
      0;  // --max-instances: knowledge-base sizes above are skipped (0: none)
  int repeats() const { return quick ? 3 : 7; }
};

// One row of the report: ours beside the baseline measured in the same run on the same input.
struct CaseResult {
  std::string name;
  double ours_ms = 0;
  double baseline_ms = 0;
  nlohmann::json extra = nlohmann::json::object();  // case-specific figures (errors, counts)
};

// Median time in ms of one call of fn over `repeats` samples; calls shorter than 10 ms are
// timed in batches (a sample is then the mean of a batch). Wall time, or the calling thread's CPU
// time after UseThreadCpuTime(true) (--cpu-time: every case timed by MedianMs runs on one thread,
// so its time is then what it costs, whatever else the machine runs).
double MedianMs(int repeats, const std::function<void()>& fn);
void UseThreadCpuTime(bool on);

// Ours and its peers timed side by side on the same input, by one rule for every side: `rounds`
// rounds, each taking one sample of every call (a batch lasting at least 10 ms, its size fixed
// per call by two warm-up calls), the order rotated by one each round so that no call always
// runs first or after the same other call. Per call, in ms per call: the minimum over the rounds
// (the sample least disturbed by other work on the machine: with --cpu-time only cache and
// frequency effects remain, and they only add) and the median.
struct InterleavedTimes {
  std::vector<double> min_ms, median_ms;
};
InterleavedTimes InterleavedMs(int rounds, const std::vector<std::function<void()>>& calls);
double Median(std::vector<double> values);

// Each case appends its rows, or a note when its input or module is absent.
using CaseFn = void (*)(const Options&, std::vector<CaseResult>*, std::vector<std::string>*);
void IcpPairCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void IcpPairSampleCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void KdTreeNearestCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void VoxelGridCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void PrimGeomObjectCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void PrimGeomSampleCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void ClassifyGrowthCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void KbScaleCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void ShortlistRecallCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void ParallelClassifyCase(const Options&, std::vector<CaseResult>*,
                          std::vector<std::string>* notes);
void MeshRenderCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
// Needs storage/ (built with AFFORDANCE_BUILD_SERVER); absent otherwise.
void EngineBackendsCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void StartupScaleCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void StartupDeferredCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void StartupStoreCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);
void StoreBackendsCase(const Options&, std::vector<CaseResult>*, std::vector<std::string>* notes);

}  // namespace affordance::bench
