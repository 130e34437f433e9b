// nanoflann's kd-tree (KDTreeSingleIndexAdaptor, L2_Simple, its default leaf size of 10, built
// by the constructor) over the points, queried through a KNNResultSet as its examples do.
#include <memory>
#include <nanoflann.hpp>

#include "bench/tools/peers.h"

namespace affordance::bench::peers {
namespace {

// nanoflann's dataset adaptor over core::Points.
struct PointsAdaptor {
  const core::Points* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t index, std::size_t dim) const { return (*points)[index][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                 PointsAdaptor, 3, std::uint32_t>;

}  // namespace

void AppendNanoflannKnn(const core::Points& points, std::vector<KnnPeer>* peers) {
  auto data = std::make_shared<core::Points>(points);
  auto adaptor = std::make_shared<PointsAdaptor>(PointsAdaptor{data.get()});
  auto tree = std::make_shared<Tree>(3, *adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  peers->push_back({"nanoflann",
                    [adaptor] {
                      const Tree fresh(3, *adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
                      (void)fresh;
                    },
                    [data, adaptor, tree](const core::Points& queries, int k) {
                      std::vector<std::uint32_t> index(k);
                      std::vector<float> squared(k);
                      double sum = 0;
                      for (const auto& q : queries) {
                        nanoflann::KNNResultSet<float, std::uint32_t> result(k);
                        result.init(index.data(), squared.data());
                        tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
                        for (std::size_t i = 0; i < result.size(); ++i) sum += squared[i];
                      }
                      return sum;
                    }});
}

}  // namespace affordance::bench::peers
