#include "bench/bench_util.h"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace affordance::bench {

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

namespace {

// A timed sample lasts at least this long: calls shorter than that are timed in batches, so
// that a sample of a millisecond-long call is not one scheduler tick's noise.
constexpr double kMinSampleMs = 10;

bool thread_cpu_time = false;

double NowMs() {
  if (!thread_cpu_time)
    return std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

double ElapsedMs(double start_ms) { return NowMs() - start_ms; }

}  // namespace

void UseThreadCpuTime(bool on) { thread_cpu_time = on; }

double MedianMs(int repeats, const std::function<void()>& fn) {
  // The first call sizes the batches (and warms the caches); it is a sample itself only when
  // it is long enough to stand alone.
  double start = NowMs();
  fn();
  const double first_ms = ElapsedMs(start);
  const int batch =
      first_ms >= kMinSampleMs
          ? 1
          : static_cast<int>(std::min(1000.0, std::ceil(kMinSampleMs / std::max(first_ms, 1e-3))));
  std::vector<double> ms;
  if (batch == 1) ms.push_back(first_ms);
  while (static_cast<int>(ms.size()) < repeats) {
    start = NowMs();
    for (int i = 0; i < batch; ++i) fn();
    ms.push_back(ElapsedMs(start) / batch);
  }
  return Median(ms);
}

InterleavedTimes InterleavedMs(int rounds, const std::vector<std::function<void()>>& calls) {
  const std::size_t n = calls.size();
  std::vector<int> batch(n, 1);
  for (std::size_t c = 0; c < n; ++c) {
    calls[c]();  // the first call warms the caches (and, for ours, nothing is kept across calls)
    const double start = NowMs();
    calls[c]();
    const double ms = ElapsedMs(start);
    batch[c] =
        ms >= kMinSampleMs
            ? 1
            : static_cast<int>(std::min(1000.0, std::ceil(kMinSampleMs / std::max(ms, 1e-3))));
  }
  std::vector<std::vector<double>> samples(n);
  for (int round = 0; round < rounds; ++round)
    for (std::size_t step = 0; step < n; ++step) {
      const std::size_t c = (step + static_cast<std::size_t>(round)) % n;
      const double start = NowMs();
      for (int i = 0; i < batch[c]; ++i) calls[c]();
      samples[c].push_back(ElapsedMs(start) / batch[c]);
    }
  InterleavedTimes times;
  for (const std::vector<double>& s : samples) {
    times.min_ms.push_back(s.empty() ? 0 : *std::min_element(s.begin(), s.end()));
    times.median_ms.push_back(Median(s));
  }
  return times;
}

}  // namespace affordance::bench
