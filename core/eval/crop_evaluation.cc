#include "core/eval/crop_evaluation.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <random>

#include "core/eval/fold_split.h"
#include "core/preprocess/preprocess.h"
#include "core/search/kdtree.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

using Clock = std::chrono::steady_clock;

// One labelled object: its clean cut-out and its crop, each described without and with isolation.
// What isolation kept of one crop.
struct CropIsolation {
  bool measured = false;
  std::size_t crop_points = 0, kept = 0, kept_object = 0, crop_object = 0;
  std::size_t kept_support = 0;  // kept points of the ground-truth labels below the divisor
  int planes_removed = 0;
  bool fell_back = false;
  double ms = 0;
};

struct CropTrial {
  std::string path, frame;
  std::vector<std::string> labels;
  std::optional<Representation> clean[2], crop[2];  // [isolation]
  CropIsolation isolation;
  double clean_kept_fraction = 0;
  std::string error;
};

// "objects/learn3_obj2.pcd" -> "learn3"; nullopt if the name does not follow it.
std::optional<std::string> FrameOf(const std::string& path) {
  std::string stem = path.substr(path.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  const std::size_t at = stem.rfind("_obj");
  if (at == std::string::npos || at + 4 >= stem.size()) return std::nullopt;
  const std::string digits = stem.substr(at + 4);
  if (!std::all_of(digits.begin(), digits.end(), ::isdigit) || digits.size() > 6)
    return std::nullopt;
  return stem.substr(0, at);
}

Cloud Unorganized(Points points) {
  Cloud cloud;
  cloud.points = std::move(points);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  return cloud;
}

// Of `points`, how many have a nearest crop point of object `id`.
std::size_t ObjectCount(const Points& points, const KdTree& crop_tree, const Crop& crop,
                        std::uint32_t id, std::uint32_t divisor) {
  std::size_t count = 0;
  for (const Point& p : points) {
    float d2 = 0;
    const int nearest = crop_tree.Nearest(p, &d2);
    if (nearest >= 0 && crop.label[nearest] / divisor == id) ++count;
  }
  return count;
}

CropIsolation MeasureIsolation(const Crop& crop, std::uint32_t id, const CropEvalOptions& options) {
  CropIsolation m;
  // The configuration Describe would use for this crop (the large-object profile resolved).
  const PipelineConfig pipeline = ConfigFor(Unorganized(crop.points), options.eval.pipeline);
  const IsolationConfig& isolation = pipeline.isolation;
  const bool split = isolation.surfaces.enabled && crop.image.organized();
  auto start = Clock::now();
  StatusOr<SurfaceSplit> surfaces = split ? SplitSurfaces(crop.image, isolation.surfaces)
                                          : StatusOr<SurfaceSplit>(SurfaceSplit{});
  if (!surfaces.ok()) return m;
  const double split_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  const StatusOr<Points> preprocessed = Preprocess(Unorganized(crop.points), pipeline.preprocess);
  if (!preprocessed.ok()) return m;
  const StatusOr<Points> split_points =
      split ? Preprocess(Unorganized(surfaces->points), pipeline.preprocess) : preprocessed;
  if (!split_points.ok()) return m;
  start = Clock::now();
  StatusOr<IsolatedObject> object = IsolateObject(*split_points, isolation);
  m.ms = split_ms + std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!object.ok()) return m;
  const KdTree tree(crop.points);
  m.measured = true;
  m.crop_points = preprocessed->size();
  m.kept = object->points.size();
  m.planes_removed = object->planes_removed;
  m.fell_back = object->fell_back;
  m.kept_object = ObjectCount(object->points, tree, crop, id, options.label_divisor);
  m.kept_support = ObjectCount(object->points, tree, crop, 0, options.label_divisor);
  m.crop_object = ObjectCount(*preprocessed, tree, crop, id, options.label_divisor);
  return m;
}

IsolationSummary Summarise(const std::vector<CropIsolation>& crops) {
  IsolationSummary s;
  std::vector<double> ms;
  for (const CropIsolation& m : crops) {
    if (!m.measured) continue;
    ++s.crops;
    s.crop_points += double(m.crop_points);
    s.kept_points += double(m.kept);
    s.object_points += double(m.crop_object);
    const double precision = m.kept ? double(m.kept_object) / double(m.kept) : 0.0;
    const double recall = m.crop_object ? double(m.kept_object) / double(m.crop_object) : 0.0;
    s.crop_precision += m.crop_points ? double(m.crop_object) / double(m.crop_points) : 0.0;
    s.precision += precision;
    s.recall += recall;
    s.precision_min = std::min(s.precision_min, precision);
    s.recall_min = std::min(s.recall_min, recall);
    s.fell_back += m.fell_back ? 1 : 0;
    s.planes_removed += m.planes_removed;
    ms.push_back(m.ms);
  }
  if (s.crops == 0) return s;
  for (double* mean : {&s.crop_points, &s.kept_points, &s.object_points, &s.crop_precision,
                       &s.precision, &s.recall, &s.planes_removed})
    *mean /= s.crops;
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  s.isolate_ms_p50 = ms[ms.size() / 2];
  return s;
}

void RunFrame(const std::string& frame_path, std::vector<CropTrial*>& trials,
              const CropEvalOptions& options) {
  StatusOr<Cloud> frame = ReadCloudFile(frame_path, options.eval.read_limits);
  if (frame.ok() && frame->label.size() != frame->points.size())
    frame = InvalidArgument("no per-point label");
  for (std::size_t t = 0; t < trials.size(); ++t) {
    CropTrial& trial = *trials[t];
    if (!frame.ok()) {
      trial.error = frame_path + ": " + frame.status().ToString();
      continue;
    }
    StatusOr<Cloud> clean = ReadCloudFile(trial.path, options.eval.read_limits);
    if (!clean.ok()) {
      trial.error = trial.path + ": " + clean.status().ToString();
      continue;
    }
    const std::uint32_t id = GroundTruthId(*frame, *clean, options.label_divisor);
    const Crop crop = CropAroundObject(*frame, id, options.margin_m, options.label_divisor);
    if (id == 0 || crop.points.empty()) {
      trial.error = trial.path + ": no object of its frame has its points";
      continue;
    }
    const Cloud crop_cloud = Unorganized(crop.points);
    for (int iso = 0; iso < 2; ++iso) {
      PipelineConfig pipeline = options.eval.pipeline;
      pipeline.isolation.enabled = iso == 1;
      StatusOr<Representation> c = Describe(*clean, pipeline);
      StatusOr<Representation> q = Describe(crop_cloud, pipeline);
      if (!c.ok() || !q.ok()) {
        trial.error = trial.path + ": " + (c.ok() ? q.status() : c.status()).ToString();
        break;
      }
      trial.clean[iso] = std::move(c).value();
      trial.crop[iso] = std::move(q).value();
    }
    if (!trial.error.empty()) continue;

    trial.isolation = MeasureIsolation(crop, id, options);
    const std::size_t clean_points = trial.clean[0]->cloud.size();
    trial.clean_kept_fraction =
        clean_points ? double(trial.clean[1]->cloud.size()) / double(clean_points) : 0.0;
  }
}

std::vector<CropOutcome> CropOutcomes(const std::vector<const CropTrial*>& usable,
                                      const std::vector<OpenSetOutcome>& outcomes) {
  std::map<std::string, const OpenSetOutcome*> by_path;
  for (const OpenSetOutcome& o : outcomes) by_path[o.path] = &o;
  std::vector<CropOutcome> crops;
  for (const CropTrial* t : usable) {
    CropOutcome c;
    c.path = t->path;
    const CropIsolation& m = t->isolation;
    c.kept = m.kept;
    c.planes_removed = m.planes_removed;
    c.support = m.kept ? double(m.kept_support) / double(m.kept) : 0.0;
    c.precision = m.kept ? double(m.kept_object) / double(m.kept) : 0.0;
    c.recall = m.crop_object ? double(m.kept_object) / double(m.crop_object) : 0.0;
    const auto it = by_path.find(t->path);
    if (it != by_path.end()) {
      c.novelty_ratio = it->second->novelty_ratio;
      c.rejected = it->second->rejected;
      c.right = !c.rejected && it->second->nearest_right;
    }
    crops.push_back(c);
  }
  return crops;
}

}  // namespace

std::uint32_t GroundTruthId(const Cloud& frame, const Cloud& clean, std::uint32_t divisor) {
  std::map<std::uint32_t, std::size_t> count;
  for (std::size_t i = 0; i < frame.points.size(); ++i)
    if (frame.points[i].allFinite() && frame.label[i] >= divisor) ++count[frame.label[i] / divisor];
  const auto valid = static_cast<std::size_t>(std::count_if(
      clean.points.begin(), clean.points.end(), [](const Point& p) { return p.allFinite(); }));
  for (const auto& [id, n] : count)
    if (n == valid) return id;
  return 0;
}

Crop CropAroundObject(const Cloud& frame, std::uint32_t object_id, float margin_m,
                      std::uint32_t divisor) {
  Crop crop;
  if (frame.label.size() != frame.points.size() || divisor == 0) return crop;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  bool any = false;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    if (frame.label[i] / divisor != object_id || !frame.points[i].allFinite()) continue;
    lo = lo.cwiseMin(frame.points[i]);
    hi = hi.cwiseMax(frame.points[i]);
    any = true;
  }
  if (!any) return crop;
  lo.array() -= margin_m;
  hi.array() += margin_m;
  const auto inside = [&](const Point& p) {
    return p.allFinite() && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  };
  std::size_t x0 = frame.width, y0 = frame.height, x1 = 0, y1 = 0;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const Point& p = frame.points[i];
    if (!inside(p)) continue;
    crop.points.push_back(p);
    crop.label.push_back(frame.label[i]);
    const std::size_t x = i % frame.width, y = i / frame.width;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (!frame.organized() || crop.points.empty()) return crop;
  Cloud& image = crop.image;
  image.width = static_cast<std::uint32_t>(x1 - x0 + 1);
  image.height = static_cast<std::uint32_t>(y1 - y0 + 1);
  for (std::size_t y = y0; y <= y1; ++y)
    for (std::size_t x = x0; x <= x1; ++x) {
      const std::size_t i = y * frame.width + x;
      const bool in = inside(frame.points[i]);
      image.points.push_back(in ? frame.points[i]
                                : Point::Constant(std::numeric_limits<float>::quiet_NaN()));
      image.label.push_back(in ? frame.label[i] : 0);
    }
  return crop;
}

IsolationSummary MeasureCropIsolation(const std::vector<Crop>& crops,
                                      const std::vector<std::uint32_t>& ids,
                                      const CropEvalOptions& options) {
  std::vector<CropIsolation> measured(std::min(crops.size(), ids.size()));
  ParallelFor(measured.size(), options.eval.threads,
              [&](std::size_t i) { measured[i] = MeasureIsolation(crops[i], ids[i], options); });
  return Summarise(measured);
}

StatusOr<CropEvalReport> EvaluateCrops(const std::string& index_csv,
                                       const CropEvalOptions& options) {
  if (options.folds < 2) return InvalidArgument("cross-validation needs at least 2 folds");
  if (!(options.margin_m >= 0)) return InvalidArgument("the crop margin must be >= 0");
  if (options.label_divisor == 0) return InvalidArgument("label_divisor must be positive");
  AFF_RETURN_IF_ERROR(options.eval.pipeline.isolation.Validate());
  AFF_ASSIGN_OR_RETURN(std::vector<ManifestEntry> entries, ReadManifest(index_csv));
  const std::string frames_dir = !options.frames_dir.empty() ? options.frames_dir
                                 : index_csv.find('/') == std::string::npos
                                     ? std::string("frames")
                                     : index_csv.substr(0, index_csv.rfind('/')) + "/frames";

  std::vector<CropTrial> trials(entries.size());
  std::map<std::string, std::vector<std::size_t>> by_frame;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto key = FrameOf(entries[i].file);
    if (!key) return InvalidArgument(entries[i].file + ": expected <frame>_obj<k>.pcd");
    trials[i].path = entries[i].file;
    trials[i].labels = entries[i].labels;
    trials[i].frame = *key;
    by_frame[*key].push_back(i);
  }
  std::vector<std::string> frames;
  for (const auto& [frame, members] : by_frame) frames.push_back(frame);
  ParallelFor(frames.size(), options.eval.threads, [&](std::size_t f) {
    std::vector<CropTrial*> group;
    for (std::size_t i : by_frame[frames[f]]) group.push_back(&trials[i]);
    RunFrame(frames_dir + "/" + frames[f] + ".pcd", group, options);
  });

  CropEvalReport report;
  std::vector<const CropTrial*> usable;
  std::vector<CropIsolation> isolations;
  for (const CropTrial& t : trials) {
    if (!t.error.empty()) {
      report.skipped.push_back(t.error);
      continue;
    }
    usable.push_back(&t);
    isolations.push_back(t.isolation);
    report.clean_kept_fraction += t.clean_kept_fraction;
    if (t.clean_kept_fraction >= 1.0) ++report.clean_kept_all;
  }
  if (usable.empty()) return InvalidArgument("no usable object in " + index_csv);
  report.isolation = Summarise(isolations);
  report.clean_kept_fraction /= double(usable.size());

  // Folds of frames: shuffled with the seed, dealt round-robin.
  std::map<std::string, int> fold_of_frame;
  for (const CropTrial* t : usable) fold_of_frame[t->frame] = 0;
  std::vector<std::string> used_frames;
  for (const auto& [frame, fold] : fold_of_frame) used_frames.push_back(frame);
  std::mt19937 rng(options.eval.seed);
  std::shuffle(used_frames.begin(), used_frames.end(), rng);
  for (std::size_t i = 0; i < used_frames.size(); ++i)
    fold_of_frame[used_frames[i]] = static_cast<int>(i % options.folds);
  report.frames = static_cast<int>(used_frames.size());
  report.objects = static_cast<int>(usable.size());
  report.folds = std::min<int>(options.folds, report.frames);

  std::vector<Sample> clean[2], crop[2];
  for (int iso = 0; iso < 2; ++iso) {
    for (const CropTrial* t : usable) {
      clean[iso].push_back(Sample{t->path, t->labels, *t->clean[iso]});
      crop[iso].push_back(Sample{t->path, t->labels, *t->crop[iso]});
    }
  }
  for (int iso = 0; iso < 2; ++iso) {
    for (const bool queried_crop : {false, true}) {
      CropEvalRow row;
      row.queried = queried_crop ? "crop" : "clean";
      row.isolation = iso == 1;
      std::vector<int> fold_of(usable.size());
      for (std::size_t i = 0; i < usable.size(); ++i) fold_of[i] = fold_of_frame[usable[i]->frame];
      const FoldSplitResult result = EvaluateAcrossFolds(
          fold_of, report.folds, clean[iso], queried_crop ? crop[iso] : clean[iso], options.eval);
      row.correct = result.correct;
      row.n = result.n;
      if (queried_crop && iso == 1) {
        report.crops = CropOutcomes(usable, result.outcomes);
        for (const auto& [truth, predicted] : result.confusion)
          for (const auto& [label, count] : predicted)
            if (label != truth)
              report.wrong.push_back(truth + " -> " + label + " x" + std::to_string(count));
      }
      row.accuracy = row.n ? double(row.correct) / row.n : 0.0;
      report.rows.push_back(row);
    }
  }
  return report;
}

StatusOr<IsolationSummary> EvaluateCropIsolation(const std::vector<std::string>& frame_paths,
                                                 const CropEvalOptions& options,
                                                 std::vector<std::string>* skipped) {
  AFF_RETURN_IF_ERROR(options.eval.pipeline.isolation.Validate());
  if (options.label_divisor == 0) return InvalidArgument("label_divisor must be positive");
  std::vector<std::vector<CropIsolation>> per_frame(frame_paths.size());
  std::vector<std::string> errors(frame_paths.size());
  ParallelFor(frame_paths.size(), options.eval.threads, [&](std::size_t f) {
    StatusOr<Cloud> frame = ReadCloudFile(frame_paths[f], options.eval.read_limits);
    if (!frame.ok() || frame->label.size() != frame->points.size()) {
      errors[f] = frame_paths[f] + ": " +
                  (frame.ok() ? std::string("no per-point label") : frame.status().ToString());
      return;
    }
    std::map<std::uint32_t, bool> ids;
    for (std::size_t i = 0; i < frame->points.size(); ++i)
      if (frame->points[i].allFinite() && frame->label[i] >= options.label_divisor)
        ids[frame->label[i] / options.label_divisor] = true;
    for (const auto& [id, present] : ids) {
      const Crop crop = CropAroundObject(*frame, id, options.margin_m, options.label_divisor);
      per_frame[f].push_back(MeasureIsolation(crop, id, options));
    }
  });
  std::vector<CropIsolation> all;
  for (std::size_t f = 0; f < frame_paths.size(); ++f) {
    if (!errors[f].empty() && skipped) skipped->push_back(errors[f]);
    all.insert(all.end(), per_frame[f].begin(), per_frame[f].end());
  }
  IsolationSummary summary = Summarise(all);
  if (summary.crops == 0) return InvalidArgument("no object in the frames");
  return summary;
}

}  // namespace affordance::core
