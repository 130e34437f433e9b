#include "core/eval/scene_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>

#include "core/eval/evaluation.h"
#include "core/io/csv_table.h"
#include "core/learning/label_rule.h"

namespace affordance::core {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Nearest-rank percentile of a non-empty sample.
double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1];
}

std::string Stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

StatusOr<std::string> ReadBytes(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open " + path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return InvalidArgument("cannot size " + path);
  if (static_cast<std::size_t>(size) > max_bytes) return ResourceExhausted(path + " too large");
  in.seekg(0);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(&bytes[0], size)) return InvalidArgument("cannot read " + path);
  return bytes;
}

// Ground-truth id (label / divisor) -> index of the segment with the best IoU >= threshold.
std::map<std::uint32_t, std::size_t> MatchObjects(const std::vector<std::uint32_t>& labels,
                                                  const std::vector<SceneObject>& segments,
                                                  const SegmentationMetricsOptions& o) {
  const std::uint32_t divisor = std::max<std::uint32_t>(o.object_label_divisor, 1);
  std::map<std::uint32_t, std::size_t> gt_size;
  for (std::uint32_t l : labels) {
    if (l >= divisor) ++gt_size[l / divisor];
  }
  std::map<std::uint32_t, std::size_t> match;
  std::map<std::uint32_t, double> best;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    std::map<std::uint32_t, std::size_t> inter;
    std::size_t size = 0;
    for (std::uint32_t i : segments[s].indices) {
      if (i >= labels.size()) continue;
      ++size;
      if (labels[i] >= divisor) ++inter[labels[i] / divisor];
    }
    for (const auto& [id, n] : inter) {
      const double iou = static_cast<double>(n) / static_cast<double>(gt_size[id] + size - n);
      if (iou >= o.iou_threshold && iou > best[id]) {
        best[id] = iou;
        match[id] = s;
      }
    }
  }
  return match;
}

}  // namespace

StatusOr<std::vector<std::string>> ReadSceneManifest(const std::string& csv_path) {
  AFF_ASSIGN_OR_RETURN(const CsvTable csv, ReadCsvTable(csv_path));
  const int file = csv.Column({"file"});
  if (file < 0) return InvalidArgument(csv_path + " needs a header with a `file` column");
  const std::string folder = FolderOf(csv_path);
  std::vector<std::string> paths;
  for (const CsvTable::Row& row : csv.rows) {
    if (static_cast<int>(row.fields.size()) <= file || row.fields[file].empty())
      return csv.Error(row.line, "no file");
    paths.push_back(ResolveAgainst(folder, row.fields[file]));
  }
  return paths;
}

StatusOr<ObjectLabels> ReadObjectLabels(const std::string& csv_path) {
  AFF_ASSIGN_OR_RETURN(const CsvTable csv, ReadCsvTable(csv_path));
  const int frame = csv.Column({"frame"}), object = csv.Column({"object"}),
            label = csv.Column({"label"});
  if (frame < 0 || object < 0 || label < 0) {
    return InvalidArgument(csv_path + " needs `frame`, `object` and `label` columns");
  }
  ObjectLabels result;
  for (const CsvTable::Row& row : csv.rows) {
    if (static_cast<int>(row.fields.size()) <= std::max({frame, object, label}))
      return csv.Error(row.line, "too few columns");
    StatusOr<std::vector<std::string>> labels = ParseLabelList(row.fields[label]);
    if (!labels.ok()) return csv.Error(row.line, labels.status().message());
    if (labels->empty()) continue;
    const std::string& id = row.fields[object];
    char* end = nullptr;
    const long k = std::strtol(id.c_str(), &end, 10);
    if (id.empty() || *end != '\0' || k < 0 || k > 1000000)
      return csv.Error(row.line, "bad object id '" + id + "'");
    result[{Stem(row.fields[frame]), static_cast<int>(k)}] = std::move(labels).value();
  }
  return result;
}

SceneClassification ClassifySegments(const Cloud& cloud, SceneSegmentation segmentation,
                                     const PipelineConfig& pipeline, const Learner& learner) {
  SceneClassification result;
  result.segmentation = std::move(segmentation);
  for (const SceneObject& object : result.segmentation.objects) {
    ClassifiedObject out;
    out.object = object;
    Cloud part;
    part.points.reserve(object.indices.size());
    for (std::uint32_t i : object.indices) part.points.push_back(cloud.points[i]);
    part.width = static_cast<std::uint32_t>(part.points.size());
    StatusOr<Representation> representation = Describe(part, pipeline);
    if (!representation.ok()) {
      out.status = representation.status();
    } else {
      StatusOr<Classification> c = learner.Classify(*representation);
      if (c.ok()) {
        out.classification = std::move(c).value();
        out.predicted = PredictedLabels(out.classification);
      } else {
        out.status = c.status();
      }
    }
    result.objects.push_back(std::move(out));
  }
  return result;
}

StatusOr<SceneClassification> ClassifyScene(const Cloud& cloud, const SceneConfig& scene,
                                            const PipelineConfig& pipeline,
                                            const Learner& learner) {
  AFF_ASSIGN_OR_RETURN(SceneSegmentation segmentation, SegmentScene(cloud, scene));
  return ClassifySegments(cloud, std::move(segmentation), pipeline, learner);
}

StatusOr<SceneClassification> ClassifyScene(std::string_view bytes, const SceneConfig& scene,
                                            const PipelineConfig& pipeline, const Learner& learner,
                                            const ReadLimits& limits) {
  AFF_ASSIGN_OR_RETURN(Cloud cloud, ReadCloud(bytes, limits));
  return ClassifyScene(cloud, scene, pipeline, learner);
}

StatusOr<SceneEvalReport> EvaluateScenes(const std::vector<std::string>& frames,
                                         const SceneEvalOptions& options,
                                         const Learner* knowledge_base,
                                         const ObjectLabels* labels) {
  SceneEvalReport report;
  report.classified = knowledge_base != nullptr;
  SegmentationMetrics total;
  std::vector<double> segment_ms, classify_ms;
  for (const std::string& path : frames) {
    StatusOr<std::string> bytes = ReadBytes(path, options.read_limits.max_bytes);
    if (!bytes.ok()) {
      report.skipped.push_back(path + ": " + bytes.status().ToString());
      continue;
    }
    const auto decode_start = Clock::now();
    StatusOr<Cloud> cloud = ReadCloud(*bytes, options.read_limits);
    const double decode_ms = MsSince(decode_start);
    if (!cloud.ok() || cloud->label.size() != cloud->points.size()) {
      report.skipped.push_back(
          path + ": " +
          (cloud.ok() ? std::string("no per-point label") : cloud.status().ToString()));
      continue;
    }
    std::vector<std::uint32_t> truth = cloud->label;  // only where the sensor saw something
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!cloud->points[i].allFinite()) truth[i] = 0;
    }
    const auto start = Clock::now();
    StatusOr<SceneSegmentation> segmentation = SegmentScene(*cloud, options.scene);
    segment_ms.push_back(MsSince(start));
    if (!segmentation.ok()) {
      report.skipped.push_back(path + ": " + segmentation.status().ToString());
      continue;
    }
    std::vector<SceneObject> segments;
    if (knowledge_base == nullptr) {
      segments = std::move(segmentation).value().objects;
    } else {
      const SceneClassification c = ClassifySegments(*cloud, std::move(segmentation).value(),
                                                     options.pipeline, *knowledge_base);
      classify_ms.push_back(decode_ms + MsSince(start));  // decode + segment + classify
      const std::string stem = Stem(path);
      for (const ClassifiedObject& o : c.objects) segments.push_back(o.object);
      const std::map<std::uint32_t, std::size_t> match =
          MatchObjects(truth, segments, options.metrics);
      std::map<std::uint32_t, bool> present;
      const std::uint32_t divisor =
          std::max<std::uint32_t>(options.metrics.object_label_divisor, 1);
      for (std::uint32_t l : truth) {
        if (l >= divisor) present[l / divisor] = true;
      }
      for (const auto& [id, unused] : present) {
        if (labels == nullptr) break;
        const auto truth_labels = labels->find({stem, static_cast<int>(id)});
        if (truth_labels == labels->end()) continue;
        ++report.labelled_objects;
        const auto m = match.find(id);
        std::vector<std::string> predicted;
        if (m != match.end()) {
          ++report.labelled_recovered;
          predicted = c.objects[m->second].predicted;
          if (predicted == truth_labels->second) ++report.correct;
        }
        ++report.confusion[LabelSetKey(truth_labels->second)]
                          [m == match.end() ? std::string("(missed)") : LabelSetKey(predicted)];
      }
    }
    total.Add(EvaluateSegmentation(truth, segments, options.metrics));
    ++report.frames;
  }
  if (report.frames == 0) return InvalidArgument("no frame could be evaluated");
  report.objects = total.gt_objects;
  report.predicted = total.predicted;
  report.recovered = total.recovered;
  report.recall_iou50 = total.recall();
  report.over_segmented = total.over_segmented;
  report.under_segmented = total.under_segmented;
  report.false_positives = total.false_positives;
  report.segment_ms_p50 = Percentile(segment_ms, 0.50);
  report.segment_ms_p99 = Percentile(segment_ms, 0.99);
  if (!classify_ms.empty()) {
    report.classify_ms_p50 = Percentile(classify_ms, 0.50);
    report.classify_ms_p99 = Percentile(classify_ms, 0.99);
  }
  if (report.labelled_recovered > 0) {
    report.accuracy = static_cast<double>(report.correct) / report.labelled_recovered;
  }
  if (report.labelled_objects > 0) {
    report.end_to_end_accuracy = static_cast<double>(report.correct) / report.labelled_objects;
  }
  return report;
}

}  // namespace affordance::core
