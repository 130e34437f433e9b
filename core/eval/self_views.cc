#include "core/eval/self_views.h"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "core/eval/open_set_metrics.h"
#include "core/eval/sensor_model.h"
#include "core/preprocess/preprocess.h"
#include "core/util/parallel_for.h"

namespace affordance::core {

Point SelfViewpoint(const Point& centroid, int index, float angle_deg) {
  const float turn = (index % 2 ? 1.f : -1.f) * angle_deg * static_cast<float>(M_PI) / 180.f;
  // Views 0 and 1 turn about the vertical axis (y), 2 and 3 about the horizontal one (x), then
  // both again at twice the angle.
  const float scale = static_cast<float>(1 + index / 4);
  const Point axis = (index / 2) % 2 ? Point::UnitX() : Point::UnitY();
  return centroid + Eigen::AngleAxisf(scale * turn, axis) * (-centroid);
}

std::vector<Sample> DescribeSelfViews(const std::vector<ManifestEntry>& entries,
                                      const SelfViewOptions& views, const EvalOptions& options) {
  std::vector<std::vector<Sample>> per_entry(entries.size());
  if (views.views <= 0) return {};
  ParallelFor(entries.size(), options.threads, [&](std::size_t i) {
    const ManifestEntry& entry = entries[i];
    if (IsForeign(entry.labels)) return;
    StatusOr<Cloud> cloud = ReadCloudFile(entry.file, options.read_limits);
    if (!cloud.ok()) return;
    const Points full =
        FinitePoints(cloud->points, options.pipeline.preprocess.max_abs_coordinate_m);
    if (full.empty()) return;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Point& p : full) sum += p.cast<double>();
    const Point centroid = (sum / double(full.size())).cast<float>();
    for (int v = 0; v < views.views; ++v) {
      Cloud view;
      view.points = VisibleFrom(full, SelfViewpoint(centroid, v, views.angle_deg));
      if (view.points.size() < views.min_share * full.size()) continue;
      view.width = static_cast<std::uint32_t>(view.points.size());
      StatusOr<Representation> rep = Describe(view, options.pipeline);
      if (!rep.ok()) continue;
      Sample sample{entry.file + "#self" + std::to_string(v), entry.labels, std::move(rep).value(),
                    entry.file};
      sample.taught_only = true;
      per_entry[i].push_back(std::move(sample));
    }
  });
  std::vector<Sample> samples;
  for (auto& list : per_entry)
    for (Sample& s : list) samples.push_back(std::move(s));
  return samples;
}

}  // namespace affordance::core
