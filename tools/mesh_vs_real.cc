// mesh_vs_real: the virtual Kinect's object clouds beside the real ones. For each label, the
// real objects of a manifest and the views rendered from a mesh manifest: point count, distance
// from the sensor, point spacing (median nearest-neighbour distance), noise (median RMS distance
// to the local plane of 16 neighbours), principal extents, PrimGeom's dominant primitive type,
// and how far the mean shape descriptor of the renders lies from the real one (relative to the
// distance between the real labels' means). Prints a Markdown table.
//
// usage: mesh_vs_real REAL.csv MESHES.csv [--views N] [--threads N] [--noise-correlation PX]
//        [--axial-sigma M] [--list]
// --list first prints each real object's distance, extents and dominant primitive.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/geometry/neighbourhood_pca.h"
#include "core/io/cloud_reader.h"
#include "core/io/manifest.h"
#include "core/pipeline/pipeline.h"
#include "core/search/kdtree.h"
#include "core/util/parallel_for.h"
#include "core/virtual_sensor/mesh_views.h"
#include "mesh/mesh_loader.h"

namespace {

using affordance::core::Point;
using affordance::core::Points;

struct CloudStats {
  double points = 0, distance_m = 0, spacing_mm = 0, noise_mm = 0;
  Eigen::Vector3d extents_cm = Eigen::Vector3d::Zero();  // descending
  std::string dominant;                                  // PrimGeom's largest primitive
  std::vector<float> descriptor;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

CloudStats Measure(const Points& points, const affordance::core::PipelineConfig& pipeline) {
  CloudStats s;
  s.points = static_cast<double>(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point& p : points) mean += p.cast<double>();
  mean /= s.points;
  s.distance_m = mean.norm();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& p : points)
    cov += (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Point& p : points) {
    const Eigen::Vector3d q = pca.eigenvectors().transpose() * (p.cast<double>() - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  s.extents_cm = 100 * (hi - lo);
  std::sort(s.extents_cm.data(), s.extents_cm.data() + 3, std::greater<double>());
  const affordance::core::KdTree tree(points);
  std::vector<double> spacing, noise;
  std::vector<int> idx;
  std::vector<float> d2;
  const std::size_t step = std::max<std::size_t>(1, points.size() / 500);
  for (std::size_t i = 0; i < points.size(); i += step) {
    tree.KNearest(points[i], 16, &idx, &d2);
    if (idx.size() < 16) continue;
    spacing.push_back(1000 * std::sqrt(d2[1]));
    const auto local = affordance::core::AnalyseNeighbourhood(points, idx, points[i]);
    noise.push_back(1000 * std::sqrt(local.eigenvalues(0)));
  }
  s.spacing_mm = Median(spacing);
  s.noise_mm = Median(noise);
  affordance::core::Cloud cloud;
  cloud.points = points;
  cloud.width = static_cast<std::uint32_t>(points.size());
  auto rep = affordance::core::Describe(cloud, pipeline);
  if (rep.ok()) {
    s.descriptor = rep->descriptor;
    int best = -1;
    for (const auto& p : rep->primitives)
      if (best < 0 || p.inliers > rep->primitives[best].inliers)
        best = int(&p - &rep->primitives[0]);
    s.dominant =
        best < 0 ? "none" : affordance::core::PrimitiveTypeName(rep->primitives[best].type);
  }
  return s;
}

std::vector<float> MeanDescriptor(const std::vector<CloudStats>& all) {
  std::vector<float> mean;
  int n = 0;
  for (const CloudStats& s : all) {
    if (s.descriptor.empty()) continue;
    if (mean.empty()) mean.assign(s.descriptor.size(), 0.f);
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += s.descriptor[i];
    ++n;
  }
  for (float& v : mean) v /= std::max(n, 1);
  return mean;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: %s REAL.csv MESHES.csv [--views N] [--threads N] [--noise-correlation PX] "
                 "[--axial-sigma M] [--list]\n",
                 argv[0]);
    return 2;
  }
  affordance::core::MeshViewsConfig render;
  int threads = 2;
  bool list = false;
  for (int i = 3; i < argc; ++i)
    if (!std::strcmp(argv[i], "--list")) list = true;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--views")) render.views.views_per_mesh = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--axial-sigma"))
      render.sensor.axial_sigma_at_1m_m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--noise-correlation"))
      render.sensor.noise_correlation_px = std::atoi(argv[i + 1]);
  }
  auto real = affordance::core::ReadManifest(argv[1]);
  auto meshes = affordance::core::ReadManifest(argv[2]);
  if (!real.ok() || !meshes.ok()) {
    std::fprintf(stderr, "cannot read %s\n", !real.ok() ? argv[1] : argv[2]);
    return 1;
  }
  const affordance::core::PipelineConfig pipeline;
  // (source, label) -> per-cloud stats.
  std::map<std::pair<std::string, std::string>, std::vector<CloudStats>> groups;
  std::mutex mutex;
  affordance::core::ParallelFor(real->size(), threads, [&](std::size_t i) {
    auto cloud = affordance::core::ReadCloudFile((*real)[i].file);
    if (!cloud.ok()) return;
    Points finite;
    for (const Point& p : cloud->points)
      if (p.allFinite()) finite.push_back(p);
    CloudStats s = Measure(finite, pipeline);
    std::lock_guard<std::mutex> lock(mutex);
    if (list)
      std::printf("%s %s %.2f m %.0f x %.0f x %.0f cm %s\n", (*real)[i].file.c_str(),
                  (*real)[i].labels.front().c_str(), s.distance_m, s.extents_cm[0], s.extents_cm[1],
                  s.extents_cm[2], s.dominant.c_str());
    groups[{"real", (*real)[i].labels.front()}].push_back(std::move(s));
  });
  affordance::core::ParallelFor(meshes->size(), threads, [&](std::size_t i) {
    auto mesh = affordance::mesh::LoadMesh((*meshes)[i].file);
    if (!mesh.ok()) return;
    auto views = affordance::core::RenderMeshViews(*mesh, render, 7919 + i);
    if (!views.ok()) return;
    for (const auto& view : *views) {
      CloudStats s = Measure(view.cloud.points, pipeline);
      std::lock_guard<std::mutex> lock(mutex);
      groups[{"rendered", (*meshes)[i].labels.front()}].push_back(std::move(s));
    }
  });

  std::printf(
      "| label | source | clouds | points | distance m | spacing mm | noise mm | extents cm "
      "| dominant primitive | descriptor offset "
      "|\n|---|---|---:|---:|---:|---:|---:|---|---|---:|\n");
  std::map<std::string, std::vector<float>> real_means;
  for (const auto& [key, all] : groups)
    if (key.first == "real") real_means[key.second] = MeanDescriptor(all);
  // Distance between the real labels' mean descriptors: the scale of the offsets.
  double between = 0;
  if (real_means.size() >= 2)
    between = affordance::core::DescriptorDistance(real_means.begin()->second,
                                                   std::next(real_means.begin())->second);
  for (const std::string source : {"real", "rendered"}) {
    for (const auto& [key, all] : groups) {
      if (key.first != source) continue;
      std::vector<double> points, distance, spacing, noise, e0, e1, e2;
      std::map<std::string, int> dominant;
      for (const CloudStats& s : all) {
        points.push_back(s.points);
        distance.push_back(s.distance_m);
        spacing.push_back(s.spacing_mm);
        noise.push_back(s.noise_mm);
        e0.push_back(s.extents_cm[0]);
        e1.push_back(s.extents_cm[1]);
        e2.push_back(s.extents_cm[2]);
        ++dominant[s.dominant];
      }
      std::string types;
      for (const auto& [type, n] : dominant)
        types += (types.empty() ? "" : ", ") + type + " " +
                 std::to_string(100 * n / int(all.size())) + "%";
      const double offset = between > 0 ? affordance::core::DescriptorDistance(
                                              MeanDescriptor(all), real_means[key.second]) /
                                              between
                                        : 0;
      std::printf(
          "| %s | %s | %zu | %.0f | %.2f | %.2f | %.2f | %.0f x %.0f x %.0f | %s | %.2f |\n",
          key.second.c_str(), source.c_str(), all.size(), Median(points), Median(distance),
          Median(spacing), Median(noise), Median(e0), Median(e1), Median(e2), types.c_str(),
          offset);
    }
  }
  std::printf(
      "\nMedians per cloud. Descriptor offset: distance of the group's mean shape descriptor "
      "from the real objects' mean of the same label, divided by the distance between the "
      "real labels' means (%.3f).\n",
      between);
  return 0;
}
