#pragma once
// Markdown tables and pictures (drawing/eval_pictures.h) of evaluation reports, for a person.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/status.h"

namespace affordance::client {

struct Method {
  core::SimilarityKind similarity;
  core::SimilarityKind rerank;
  core::LearnerKind learner;
};
// Every similarity x learner (cascade reranked by ICP and by the PrimGeom heuristic).
std::vector<Method> AllMethods();

std::string ConfusionMarkdown(const core::EvalReport& report);
std::string ComparisonMarkdown(const std::vector<core::EvalReport>& reports, float voxel_m);
// report.md (comparison or single report), confusion.svg (of the first/best report) and
// methods.svg (accuracy per method) into `directory` (created if missing).
core::Status WriteReport(const std::string& directory, const std::vector<core::EvalReport>& reports,
                         float voxel_m);

}  // namespace affordance::client
