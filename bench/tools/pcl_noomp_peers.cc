// Stock PCL's ICP and KdTreeFLANN compiled into the bench without -fopenmp: FLANN's per-query
// `#pragma omp parallel` (two futex calls per query in the packaged library) becomes plain code.
// The point type is the bench's own, so every template is instantiated here from PCL's headers
// (PCL_NO_PRECOMPILE) and none of the packaged library's OpenMP builds is linked in its place.
#define PCL_NO_PRECOMPILE
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <memory>

#include "bench/tools/peers.h"

#ifdef _OPENMP
#error "pcl_noomp_peers.cc must be compiled without OpenMP"
#endif

namespace affordance::bench {

struct EIGEN_ALIGN16 NoOmpPoint {
  PCL_ADD_POINT4D;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace affordance::bench

POINT_CLOUD_REGISTER_POINT_STRUCT(affordance::bench::NoOmpPoint,
                                  (float, x, x)(float, y, y)(float, z, z))

namespace affordance::bench::peers {
namespace {

using Cloud = pcl::PointCloud<NoOmpPoint>;

NoOmpPoint ToPoint(const core::Point& p) {
  NoOmpPoint q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  q.data[3] = 1.f;
  return q;
}

Cloud::Ptr ToCloud(const core::Points& points) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(ToPoint(p));
  return cloud;
}

}  // namespace

void AppendPclNoOmpIcp(const core::Points& source, const core::Points& target,
                       const IcpSettings& settings, std::vector<IcpPeer>* peers) {
  const Cloud::Ptr pcl_source = ToCloud(source), pcl_target = ToCloud(target);
  peers->push_back({"pcl-noomp", "point_to_point", [=] {
                      pcl::IterativeClosestPoint<NoOmpPoint, NoOmpPoint> icp;
                      icp.setMaximumIterations(settings.max_iterations);
                      icp.setMaxCorrespondenceDistance(settings.max_correspondence_m);
                      icp.setInputSource(pcl_source);
                      icp.setInputTarget(pcl_target);
                      Cloud aligned;
                      icp.align(aligned);
                      return Eigen::Matrix4f(icp.getFinalTransformation());
                    }});
}

void AppendPclNoOmpKnn(const core::Points& points, std::vector<KnnPeer>* peers) {
  const Cloud::Ptr cloud = ToCloud(points);
  auto tree = std::make_shared<pcl::KdTreeFLANN<NoOmpPoint>>();
  tree->setInputCloud(cloud);
  peers->push_back({"pcl-noomp",
                    [cloud] {
                      pcl::KdTreeFLANN<NoOmpPoint> fresh;
                      fresh.setInputCloud(cloud);
                    },
                    [tree](const core::Points& queries, int k) {
                      std::vector<int> index(k);
                      std::vector<float> squared(k);
                      double sum = 0;
                      for (const auto& q : queries) {
                        const int found = tree->nearestKSearch(ToPoint(q), k, index, squared);
                        for (int i = 0; i < found; ++i) sum += squared[i];
                      }
                      return sum;
                    }});
}

}  // namespace affordance::bench::peers
