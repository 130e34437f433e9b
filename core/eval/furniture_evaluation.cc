#include "core/eval/furniture_evaluation.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <random>

#include "core/eval/crop_evaluation.h"
#include "core/eval/describe_variants.h"
#include "core/eval/fold_split.h"
#include "core/eval/sensor_model.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

// One piece of one room, as taught and as asked.
struct Piece {
  int room = 0;      // index within its set
  std::string path;  // "<set>/room<seed>/<kind><id>", for messages
  std::vector<std::string> labels;
  std::uint32_t id = 0;
  Cloud taught, crop_a, crop_b, clean_b;  // the crops as their image patches (organized)
  Cloud taught_crop;                      // the first teaching view's crop (with context)
  std::vector<Cloud> taught_views;        // partial views synthesised from the fused scan
  Crop labelled_crop_b;                   // crop_b with its ground truth
  double share_a = 0, share_b = 0;
};

Points InstancePoints(const Cloud& cloud, std::uint32_t id) {
  Points points;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.label[i] == id && cloud.points[i].allFinite()) points.push_back(cloud.points[i]);
  return points;
}

double ShareOf(const Crop& crop, std::uint32_t id) {
  if (crop.points.empty()) return 0;
  const auto n = std::count(crop.label.begin(), crop.label.end(), id);
  return static_cast<double>(n) / static_cast<double>(crop.points.size());
}

// Every piece of one room; pieces seen by fewer than min_points in any view are counted in
// *skipped.
Status RenderRoom(const std::string& set_name, const FurnitureRoomSet& set, int r,
                  const FurnitureEvalOptions& o, std::vector<Piece>* pieces, int* skipped) {
  const std::uint64_t seed = set.first_seed + static_cast<std::uint64_t>(r);
  AFF_ASSIGN_OR_RETURN(const FurnitureRoom room, GenerateFurnitureRoom(set.rooms, seed));
  for (std::uint32_t id = kWallInstance + 1; id <= room.instances.size(); ++id) {
    const std::uint64_t piece_seed = seed * 7919u + id;
    AFF_ASSIGN_OR_RETURN(const auto teach_poses,
                         InstanceViews(room, id, o.teach_views, o.view, piece_seed));
    AFF_ASSIGN_OR_RETURN(const auto ask_pose,
                         InstanceViews(room, id, 1, o.view, piece_seed + 1'000'003u));
    Piece piece;
    piece.room = r;
    piece.labels = {room.instances[id - 1].label};
    piece.path = set_name + "/room" + std::to_string(seed) + "/" +
                 FurnitureKindName(room.instances[id - 1].kind) + std::to_string(id);
    // Fused in the first view's camera frame, as a registered scan would be.
    const Eigen::Isometry3f first = teach_poses.front();
    for (std::size_t v = 0; v < teach_poses.size(); ++v) {
      AFF_ASSIGN_OR_RETURN(const Cloud view,
                           RenderRoomView(room, teach_poses[v], o.sensor_a, piece_seed * 31 + v));
      if (v == 0) piece.taught_crop = CropAroundObject(view, id, o.margin_m, 1).image;
      const Eigen::Isometry3f first_from_view = first * teach_poses[v].inverse();
      for (const Point& p : InstancePoints(view, id))
        piece.taught.points.push_back(first_from_view * p);
    }
    AFF_ASSIGN_OR_RETURN(const Cloud asked_a,
                         RenderRoomView(room, ask_pose.front(), o.sensor_a, piece_seed * 31 + 17));
    AFF_ASSIGN_OR_RETURN(const Cloud asked_b,
                         RenderRoomView(room, ask_pose.front(), o.sensor_b, piece_seed * 31 + 19));
    const Crop crop_a = CropAroundObject(asked_a, id, o.margin_m, 1);
    const Crop crop_b = CropAroundObject(asked_b, id, o.margin_m, 1);
    piece.clean_b.points = InstancePoints(asked_b, id);
    const std::size_t seen_a = InstancePoints(asked_a, id).size();
    if (piece.taught.size() < o.min_points || seen_a < o.min_points ||
        piece.clean_b.size() < o.min_points) {
      ++*skipped;
      continue;
    }
    piece.id = id;
    // A piece the first teaching view barely sees is taught with context by its fused scan.
    if (piece.taught_crop.size() < o.min_points) piece.taught_crop = piece.taught;
    for (Cloud* c : {&piece.taught, &piece.clean_b})
      c->width = static_cast<std::uint32_t>(c->points.size());
    // The views a sensor would see of the fused scan from the first teaching camera turned about
    // the vertical (image up) axis through its centroid (hidden point removal, sensor_model.h).
    Point centroid = Point::Zero();
    for (const Point& p : piece.taught.points) centroid += p;
    centroid /= static_cast<float>(piece.taught.size());
    for (const float degrees : o.synthesised_view_angles_deg) {
      const float turn = degrees * static_cast<float>(M_PI) / 180.f;
      const Point viewpoint = centroid + Eigen::AngleAxisf(turn, Point::UnitY()) * (-centroid);
      Cloud view;
      view.points = VisibleFrom(piece.taught.points, viewpoint);
      view.width = static_cast<std::uint32_t>(view.points.size());
      if (view.size() >= o.min_points) piece.taught_views.push_back(std::move(view));
    }
    piece.crop_a = crop_a.image;
    piece.crop_b = crop_b.image;
    piece.labelled_crop_b = crop_b;
    piece.share_a = ShareOf(crop_a, id);
    piece.share_b = ShareOf(crop_b, id);
    pieces->push_back(std::move(piece));
  }
  return Status::Ok();
}

// The pipeline variants each piece is described with, and what each asks.
enum Variant {
  kIsolationOff,
  kIsolationOn,
  kNoAbsoluteSize,
  kCoarseVoxel,
  kSurfaceSplit,
  kVariants
};
enum Asked { kTaught, kCropA, kCropB, kTaughtCrop, kCleanB, kAskedKinds };

struct Described {
  // [variant][asked], one Sample per usable piece (same order in all).
  std::vector<Sample> samples[kVariants][kAskedKinds];
  // The synthesised views (isolation on), each with the index of its piece's sample.
  std::vector<Sample> views;
  std::vector<int> view_of;
  std::vector<int> room_of;  // per sample
  int pieces = 0, failed = 0;
};

PipelineConfig VariantPipeline(const FurnitureEvalOptions& o, int variant) {
  PipelineConfig p = o.eval.pipeline;
  p.isolation.enabled = variant != kIsolationOff;
  if (variant == kNoAbsoluteSize) p.descriptor.absolute_size = false;
  if (variant == kCoarseVoxel) p.preprocess.voxel_leaf_m = o.coarse_voxel_leaf_m;
  if (variant == kSurfaceSplit) p.isolation.surfaces.enabled = true;
  return p;
}

Described DescribePieces(const std::vector<Piece>& pieces, const FurnitureEvalOptions& o,
                         std::vector<std::string>* errors) {
  std::vector<std::optional<Representation>> out(pieces.size() * kVariants * kAskedKinds);
  std::vector<std::string> error(pieces.size());
  std::vector<std::vector<std::optional<Representation>>> views(pieces.size());
  static const char* const kNames[] = {"taught", "crop A", "crop B", "taught crop", "clean B"};
  ParallelFor(pieces.size(), o.eval.threads, [&](std::size_t i) {
    const Piece& p = pieces[i];
    for (int v = 0; v < kVariants && error[i].empty(); ++v) {
      // The choices rows ask the crops only (the surface split also teaches with context).
      std::vector<const Cloud*> clouds{&p.taught, &p.crop_a, &p.crop_b, &p.taught_crop, &p.clean_b};
      if (v >= kNoAbsoluteSize) clouds.resize(v == kSurfaceSplit ? kTaughtCrop + 1 : kCropB + 1);
      error[i] = DescribeVariants(p.path, clouds, kNames, VariantPipeline(o, v),
                                  &out[(i * kVariants + v) * kAskedKinds]);
    }
    if (!error[i].empty()) return;
    std::vector<const Cloud*> clouds;
    for (const Cloud& view : p.taught_views) clouds.push_back(&view);
    std::vector<const char*> names(clouds.size(), "synthesised view");
    views[i].resize(clouds.size());
    error[i] = DescribeVariants(p.path, clouds, names.data(), VariantPipeline(o, kIsolationOn),
                                views[i].data());
  });
  Described d;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (!error[i].empty()) {
      errors->push_back(error[i]);
      ++d.failed;
      continue;
    }
    ++d.pieces;
    for (const auto& view : views[i]) {
      d.views.push_back(Sample{pieces[i].path, pieces[i].labels, *view, pieces[i].path});
      d.view_of.push_back(static_cast<int>(d.room_of.size()));
    }
    d.room_of.push_back(pieces[i].room);
    for (int v = 0; v < kVariants; ++v)
      for (int a = 0; a < kAskedKinds; ++a) {
        const auto& rep = out[(i * kVariants + v) * kAskedKinds + a];
        // Variants that do not ask a kind still keep the vectors aligned.
        d.samples[v][a].push_back(
            Sample{pieces[i].path, pieces[i].labels, rep ? *rep : Representation{}});
      }
  }
  return d;
}

// Always the most common taught label (ties: the first in label order), folds as
// EvaluateAcrossFolds.
FoldSplitResult Majority(const std::vector<int>& fold_of, int folds,
                         const std::vector<Sample>& samples) {
  FoldSplitResult result;
  for (int f = 0; f < folds; ++f) {
    std::map<std::string, int> taught;
    for (std::size_t i = 0; i < fold_of.size(); ++i)
      if (fold_of[i] != f) ++taught[LabelSetKey(samples[i].labels)];
    if (taught.empty()) continue;
    const std::string answer =
        std::max_element(taught.begin(), taught.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        })->first;
    for (std::size_t i = 0; i < fold_of.size(); ++i) {
      if (fold_of[i] != f) continue;
      ++result.n;
      ++result.confusion[LabelSetKey(samples[i].labels)][answer];
      if (LabelSetKey(samples[i].labels) == answer) ++result.correct;
    }
  }
  result.accuracy = result.n ? static_cast<double>(result.correct) / result.n : 0.0;
  return result;
}

// The rows of one set over the first folds_of.size() samples: fold f asks the samples of fold f
// and teaches the others (a fold >= folds is taught, never asked).
void RunRows(const Described& d, const std::vector<int>& folds_of, int folds,
             const FurnitureEvalOptions& o, FurnitureSetReport* report) {
  auto taught = [&](int v) -> const std::vector<Sample>& { return d.samples[v][kTaught]; };
  auto row = [&](const std::string& method, const std::string& sensors, const std::string& queried,
                 bool isolation, const FoldSplitResult& r) {
    report->rows.push_back({method, sensors, queried, isolation, r.correct, r.n, r.accuracy});
  };
  auto run = [&](int v, int asked, const EvalOptions& eval) {
    return EvaluateAcrossFolds(folds_of, folds, taught(v), d.samples[v][asked], eval);
  };
  row("majority", "A->B", "crop", false, Majority(folds_of, folds, taught(kIsolationOff)));
  for (const int v : {kIsolationOff, kIsolationOn}) {
    row("product", "A->A", "crop", v == kIsolationOn, run(v, kCropA, o.eval));
    const FoldSplitResult b = run(v, kCropB, o.eval);
    row("product", "A->B", "crop", v == kIsolationOn, b);
    if (v == kIsolationOn)
      for (const auto& [truth, predicted] : b.confusion)
        for (const auto& [label, count] : predicted)
          if (label != truth)
            report->wrong.push_back(truth + " -> " + label + " x" + std::to_string(count));
  }
  row("product", "A->B", "clean", false, run(kIsolationOff, kCleanB, o.eval));
  // Taught the fused scans and the views synthesised from them (of the taught pieces only).
  std::vector<int> view_folds;
  std::vector<Sample> views;
  for (std::size_t k = 0; k < d.views.size(); ++k)
    if (d.view_of[k] < static_cast<int>(folds_of.size())) {
      view_folds.push_back(folds_of[d.view_of[k]]);
      views.push_back(d.views[k]);
    }
  // A piece's scan and its views are one group (the open set's calibration leaves out a group).
  std::vector<Sample> grouped = taught(kIsolationOn);
  for (Sample& sample : grouped) sample.group = sample.path;
  row("fused + synthesised views", "A->B", "crop", true,
      EvaluateAcrossFolds(folds_of, folds, grouped, d.samples[kIsolationOn][kCropB], o.eval,
                          view_folds, views));
  EvalOptions no_open_set = o.eval;
  no_open_set.open_set.enabled = false;
  row("product, open set off", "A->B", "crop", true, run(kIsolationOn, kCropB, no_open_set));
  EvalOptions primgeom = o.eval;
  primgeom.learner.similarity = SimilarityKind::kPrimGeomHeuristic;
  row("primgeom", "A->B", "crop", true, run(kIsolationOn, kCropB, primgeom));
  row("no absolute size", "A->B", "crop", true, run(kNoAbsoluteSize, kCropB, o.eval));
  char voxel[48];
  std::snprintf(voxel, sizeof voxel, "voxel %.0f cm", 100 * o.coarse_voxel_leaf_m);
  row(voxel, "A->B", "crop", true, run(kCoarseVoxel, kCropB, o.eval));
  row("surface split", "A->A", "crop", true, run(kSurfaceSplit, kCropA, o.eval));
  row("surface split", "A->B", "crop", true, run(kSurfaceSplit, kCropB, o.eval));
  // Teaching with context: taught the crop of the first teaching view (A), through the same
  // isolation as the asked crops, so that taught and asked clouds look alike.
  const auto run_context = [&](int v, int asked) {
    return EvaluateAcrossFolds(folds_of, folds, d.samples[v][kTaughtCrop], d.samples[v][asked],
                               o.eval);
  };
  row("taught with context", "A->A", "crop", true, run_context(kIsolationOn, kCropA));
  row("taught with context", "A->B", "crop", true, run_context(kIsolationOn, kCropB));
  row("context, surface split", "A->B", "crop", true, run_context(kSurfaceSplit, kCropB));
}

void Summarise(const std::vector<Piece>& pieces, FurnitureSetReport* s) {
  // Means over the rendered pieces (described or not).
  for (const Piece& p : pieces) {
    ++s->label_counts[LabelSetKey(p.labels)];
    s->taught_points += double(p.taught.size());
    s->asked_points += double(p.clean_b.size());
    s->crop_share_a += p.share_a;
    s->crop_share_b += p.share_b;
  }
  if (pieces.empty()) return;
  for (double* mean : {&s->taught_points, &s->asked_points, &s->crop_share_a, &s->crop_share_b})
    *mean /= double(pieces.size());
}

}  // namespace

FurnitureEvalOptions::FurnitureEvalOptions() {
  validation.first_seed = 1001;
  FurnitureRoomConfig& v = validation.rooms;
  v.room_min *= 1.15f;
  v.room_max *= 1.15f;
  v.wall_height_m = 2.7f;
  for (SizeRange* r : {&v.cabinet, &v.cupboard, &v.window, &v.bed, &v.sofa, &v.table}) {
    r->min *= 1.15f;
    r->max *= 1.15f;
  }
  v.drawer_height_min_m *= 1.15f;
  v.drawer_height_max_m *= 1.15f;
}

Status FurnitureEvalOptions::Validate() const {
  AFF_RETURN_IF_ERROR(learn.rooms.Validate());
  AFF_RETURN_IF_ERROR(validation.rooms.Validate());
  AFF_RETURN_IF_ERROR(sensor_a.Validate());
  AFF_RETURN_IF_ERROR(sensor_b.Validate());
  AFF_RETURN_IF_ERROR(eval.pipeline.Validate());
  if (learn.count < 2 || validation.count < 1 || learn.count > 1000 || validation.count > 1000)
    return InvalidArgument("furniture eval: need 2..1000 learn rooms and 1..1000 validation rooms");
  const std::uint64_t learn_end = learn.first_seed + learn.count;
  const std::uint64_t validation_end = validation.first_seed + validation.count;
  if (learn.first_seed < validation_end && validation.first_seed < learn_end)
    return InvalidArgument("furniture eval: the learn and validation seed ranges overlap");
  if (teach_views < 1 || teach_views > 50)
    return InvalidArgument("furniture eval: teach_views must be in 1..50");
  if (folds < 2 || folds > learn.count)
    return InvalidArgument("furniture eval: folds must be in 2..learn rooms");
  if (!(margin_m >= 0 && margin_m <= 1))
    return InvalidArgument("furniture eval: margin_m must be in [0, 1]");
  if (!(coarse_voxel_leaf_m > 0)) return InvalidArgument("furniture eval: coarse voxel leaf > 0");
  ViewSamplingConfig views;
  views.furniture = view;
  return views.Validate();
}

StatusOr<FurnitureEvalReport> EvaluateFurniture(const FurnitureEvalOptions& o) {
  AFF_RETURN_IF_ERROR(o.Validate());
  const auto start = std::chrono::steady_clock::now();
  FurnitureEvalReport report;
  report.learn.name = "learn";
  report.validation.name = "validation";
  // Render both sets, rooms in parallel.
  std::vector<Piece> pieces[2];
  const FurnitureRoomSet* sets[2] = {&o.learn, &o.validation};
  FurnitureSetReport* set_reports[2] = {&report.learn, &report.validation};
  for (int s = 0; s < 2; ++s) {
    const int rooms = sets[s]->count;
    std::vector<std::vector<Piece>> per_room(rooms);
    std::vector<int> skipped(rooms, 0);
    std::vector<Status> status(rooms, Status::Ok());
    ParallelFor(static_cast<std::size_t>(rooms), o.eval.threads, [&](std::size_t r) {
      status[r] = RenderRoom(set_reports[s]->name, *sets[s], static_cast<int>(r), o, &per_room[r],
                             &skipped[r]);
    });
    for (int r = 0; r < rooms; ++r) {
      AFF_RETURN_IF_ERROR(status[r]);
      set_reports[s]->skipped_pieces += skipped[r];
      for (Piece& p : per_room[r]) pieces[s].push_back(std::move(p));
    }
    set_reports[s]->rooms = rooms;
  }
  // Learn pieces first, then validation ones (rooms numbered on): one description serves both.
  Summarise(pieces[0], &report.learn);
  Summarise(pieces[1], &report.validation);
  // What the product's isolation keeps of the B crops.
  CropEvalOptions isolation;
  isolation.eval = o.eval;
  isolation.eval.pipeline.isolation.enabled = true;
  isolation.label_divisor = 1;
  for (int s = 0; s < 2; ++s) {
    std::vector<Crop> crops;
    std::vector<std::uint32_t> ids;
    for (const Piece& p : pieces[s]) {
      crops.push_back(p.labelled_crop_b);
      ids.push_back(p.id);
    }
    set_reports[s]->isolation_b = MeasureCropIsolation(crops, ids, isolation);
    CropEvalOptions split = isolation;
    split.eval.pipeline.isolation.surfaces.enabled = true;
    set_reports[s]->isolation_b_split = MeasureCropIsolation(crops, ids, split);
  }
  std::vector<Piece> all = std::move(pieces[0]);
  for (Piece& p : pieces[1]) {
    p.room += o.learn.count;
    all.push_back(std::move(p));
  }
  const Described d = DescribePieces(all, o, &report.skipped);
  std::size_t n_learn = 0;
  while (n_learn < d.room_of.size() && d.room_of[n_learn] < o.learn.count) ++n_learn;
  report.learn.pieces = static_cast<int>(n_learn);
  report.validation.pieces = static_cast<int>(d.room_of.size() - n_learn);
  if (n_learn < 2 || report.validation.pieces < 1)
    return InvalidArgument(
        "furniture eval: too few pieces described" +
        (report.skipped.empty() ? std::string() : ": " + report.skipped.front()));

  // Learn: folds of rooms, shuffled with the seed, dealt round-robin.
  std::vector<int> room_order(o.learn.count);
  for (int r = 0; r < o.learn.count; ++r) room_order[r] = r;
  std::mt19937 rng(o.eval.seed);
  std::shuffle(room_order.begin(), room_order.end(), rng);
  std::vector<int> fold_of_room(o.learn.count);
  for (int i = 0; i < o.learn.count; ++i) fold_of_room[room_order[i]] = i % o.folds;
  std::vector<int> learn_folds(n_learn);
  for (std::size_t i = 0; i < n_learn; ++i) learn_folds[i] = fold_of_room[d.room_of[i]];
  RunRows(d, learn_folds, o.folds, o, &report.learn);
  // Validation: one "fold" (0) asked, every learn piece (1) taught.
  std::vector<int> validation_folds(d.room_of.size(), 0);
  for (std::size_t i = 0; i < n_learn; ++i) validation_folds[i] = 1;
  RunRows(d, validation_folds, 1, o, &report.validation);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace affordance::core
