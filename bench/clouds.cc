#include "bench/clouds.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace affordance::bench {

std::vector<std::string> PcdFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    if (entry.path().extension() == ".pcd") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

core::Points LoadPcdPoints(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  core::Points points;
  if (pcl::io::loadPCDFile(path, cloud) != 0) return points;
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      points.emplace_back(p.x, p.y, p.z);
  return points;
}

core::Points PclVoxelized(const core::Points& points, float leaf_m) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) in->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(leaf_m, leaf_m, leaf_m);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  core::Points result;
  for (const auto& p : out.points) result.emplace_back(p.x, p.y, p.z);
  return result;
}

}  // namespace affordance::bench
