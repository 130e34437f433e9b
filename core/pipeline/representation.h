#pragma once
// Everything the similarities need of one cloud, computed once (at Teach or at query time) and
// stored with an instance, so any configured similarity works without the original cloud.
#include <memory>
#include <vector>

#include "core/cloud.h"
#include "core/primgeom/primitive.h"
#include "core/search/kdtree.h"

namespace affordance::core {

struct Representation {
  Points cloud;                       // preprocessed (downsampled) points, the ICP input
  std::vector<Primitive> primitives;  // PrimGeom clusters
  std::vector<float> descriptor;      // global shape descriptor
  // Over `cloud`. Never stored: a loaded instance has none until BuildIndex, which the learner
  // calls on the instance's first use by a similarity that reads it (Learner::IndexedInstance).
  std::shared_ptr<const KdTree> tree;

  void BuildIndex() { tree = std::make_shared<const KdTree>(cloud); }
};

}  // namespace affordance::core
