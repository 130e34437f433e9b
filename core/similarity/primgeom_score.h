#pragma once
// The PrimGeom similarities of Section 4.2.2, every score in (0, 1].
#include <vector>

#include "core/primgeom/primitive.h"
#include "core/registration/icp.h"

namespace affordance::core {

// Method 1: cluster counts, (min + 1) / (max + 1).
double PrimGeomCountScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b);
// Method 2: equal cluster types, (|types(a) ∩ types(b)| + 1) / (max(n, m) + 1) with multisets.
double PrimGeomTypesScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b);

// eq. 4.1-4.4 and the type-factor table times eq. 4.5 for a cluster pair. The study's ratios
// larger/smaller are written smaller/larger so the score lies in (0, 1]. score_diff (eq. 4.5)
// uses SP_diff = points of either cluster farther than `match_distance_m` from the other after
// centroid alignment and ICP, and MAX_DIFF = |a| + |b| (the study's 640*480 made score_diff ~1
// for every pair of small clusters).
double ClusterPairScore(const Primitive& a, const Primitive& b, const IcpConfig& icp,
                        float match_distance_m);
// Type factor of the study's table (1 on the diagonal).
double TypeFactor(PrimitiveType a, PrimitiveType b);

// eq. 4.6 (optimal pairing, exact assignment) or eq. 4.7 (greedy): the best sum of pair scores
// with each cluster used at most once, divided by max(n, m). Both empty -> 1; one empty -> a small
// positive score 1 / (1 + max(n, m)) * 0.1.
double PairingScore(const std::vector<std::vector<double>>& pair_scores, bool optimal);

// size_weighted (our extension, off = the study): each pair score is weighted by the mean share
// of its two clusters' points in their objects, instead of every cluster counting 1/max(n, m), so
// a leftover fragment weighs little and the dominant primitive decides. Still in (0, 1].
double PrimGeomHeuristicScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b,
                              const IcpConfig& icp, bool optimal_pairing,
                              float match_distance_m = 0.02f, bool size_weighted = false);

}  // namespace affordance::core
