#pragma once
// The core's point cloud: a plain value type, kept free of PCL so that widely included headers
// stay cheap to compile. Convert to/from pcl::PointCloud only inside the .cc files that need PCL.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace affordance::core {

using Point = Eigen::Vector3f;  // metres, sensor frame
using Points = std::vector<Point>;

struct Cloud {
  Points points;              // width*height entries; NaN marks an invalid pixel when organized
  std::uint32_t width = 0;    // columns (organized) or number of points (height == 1)
  std::uint32_t height = 1;   // rows; > 1 means organized (e.g. 640x480 Kinect frame)
  std::vector<std::uint32_t> rgb;    // empty or one 0x00RRGGBB per point
  std::vector<std::uint32_t> label;  // empty or one per point (e.g. mOSD object labels)

  bool organized() const { return height > 1; }
  std::size_t size() const { return points.size(); }
};

}  // namespace affordance::core
