// scene_validation: the raw-scene validation table. Segments every learn frame and every
// validation frame with our core/scene (and any named variants of its configuration), PCL's
// tabletop chain and PCL's LCCP (tools/scene_baselines.h), all on the same frames with the same
// metric (core/scene/segmentation_metrics.h) and the same range and height cuts, one thread, timed
// in thread CPU time. Prints, per method, the learn set, the validation set and each validation
// group: objects, recall at IoU >= 0.5, over-, under-segmented, false positives and ms per frame
// (p50), then the same as JSON.
//
// Parameter choice is on learn frames only: with --grid, every combination of the listed values
// is run on the learn frames; --cv K folds the learn frames (by frame) and, per fold, picks the
// combination best on the other folds and scores it on the held-out fold (the cross-validated
// figure); the combination best on all learn frames is then run on the validation frames.
//
// --synthetic N adds N SYNTHETIC crowded tabletop scenes (core/virtual_sensor/tabletop_scene:
// touching, stacked and occluding boxes and cylinders, painted, the Kinect noise model; seeds
// S .. S+N-1 of --seed S) to the tuning set: the grid and the folds then run on learn + synthetic
// frames, and the tables report them as their own set. Validation frames stay report-only.
// --containers N adds N more, with open containers (mugs, pots, bowls, some holding a ball; seeds
// S .. S+N-1 of --container-seed S, 2000 unless given), as the set "containers".
//
// usage: scene_validation --learn DIR --validation FRAMES.csv [--json FILE]
//          [--methods ours,tabletop,lccp,lccp_ec_sc] [--variant NAME:key=value,...]...
//          [--grid key=v1,v2,...]... [--cv K] [--synthetic N [--seed S]]
//          [--containers N [--container-seed S]] [--per-frame] [--dump DIR] [--explain]
//
// --explain prints, for the first method, every object it misses or splits: what it is (on
// generated frames) and which segments hold how much of it.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/csv_table.h"
#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"
#include "core/virtual_sensor/tabletop_scene.h"
#include "tools/scene_baselines.h"

namespace {

using affordance::core::Cloud;
using affordance::core::SceneConfig;
using affordance::core::SegmentationMetrics;
namespace fs = std::filesystem;

struct Frame {
  std::string path, set, group;  // set: learn | synthetic | containers | validation
  std::uint64_t seed = 0;        // synthetic frames: the scene's seed (no path)
};

// A named segmenter: returns segments as input indices.
struct Method {
  std::string name;
  std::function<affordance::tools::Segments(const Cloud&)> segment;
};

struct FrameResult {
  SegmentationMetrics metrics;
  double ms = 0;
};

// ---- configuration overrides (key=value) ----
using Setter = std::function<bool(SceneConfig&, const std::string&)>;
template <typename T>
Setter Field(T SceneConfig::*member) {
  return [member](SceneConfig& c, const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') return false;
    c.*member = static_cast<T>(x);
    return true;
  };
}
const std::map<std::string, Setter>& Setters() {
  static const std::map<std::string, Setter> setters = {
      {"max_depth_m", Field(&SceneConfig::max_depth_m)},
      {"voxel_size_m", Field(&SceneConfig::voxel_size_m)},
      {"plane_distance_m", Field(&SceneConfig::plane_distance_m)},
      {"min_height_m", Field(&SceneConfig::min_height_m)},
      {"max_height_m", Field(&SceneConfig::max_height_m)},
      {"restrict_to_support_hull", Field(&SceneConfig::restrict_to_support_hull)},
      {"cluster_tolerance_m", Field(&SceneConfig::cluster_tolerance_m)},
      {"max_colour_distance", Field(&SceneConfig::max_colour_distance)},
      {"split_concave", Field(&SceneConfig::split_concave)},
      {"normal_radius_m", Field(&SceneConfig::normal_radius_m)},
      {"smooth_angle_deg", Field(&SceneConfig::smooth_angle_deg)},
      {"curvature_threshold", Field(&SceneConfig::curvature_threshold)},
      {"concave_angle_deg", Field(&SceneConfig::concave_angle_deg)},
      {"junction_strip_hops", Field(&SceneConfig::junction_strip_hops)},
      {"min_segment_voxels", Field(&SceneConfig::min_segment_voxels)},
      {"junction_colour_distance", Field(&SceneConfig::junction_colour_distance)},
      {"junction_chromaticity", Field(&SceneConfig::junction_chromaticity)},
      {"junction_colour_convex_deg", Field(&SceneConfig::junction_colour_convex_deg)},
      {"depth_edge_sigmas", Field(&SceneConfig::depth_edge_sigmas)},
      {"absorb_by_colour", Field(&SceneConfig::absorb_by_colour)},
      {"depth_edge_fraction", Field(&SceneConfig::depth_edge_fraction)},
      {"merge_occluded", Field(&SceneConfig::merge_occluded)},
      {"occluder_margin_m", Field(&SceneConfig::occluder_margin_m)},
      {"occlusion_depth_step_m", Field(&SceneConfig::occlusion_depth_step_m)},
      {"occlusion_depth_slope", Field(&SceneConfig::occlusion_depth_slope)},
      {"occlusion_max_gap_pixels", Field(&SceneConfig::occlusion_max_gap_pixels)},
      {"occlusion_min_votes", Field(&SceneConfig::occlusion_min_votes)},
      {"occlusion_max_bend_deg", Field(&SceneConfig::occlusion_max_bend_deg)},
      {"occlusion_support_tolerance_m", Field(&SceneConfig::occlusion_support_tolerance_m)},
      {"merge_contained", Field(&SceneConfig::merge_contained)},
      {"containment_fraction", Field(&SceneConfig::containment_fraction)},
      {"containment_margin_m", Field(&SceneConfig::containment_margin_m)},
      {"containment_support_tolerance_m", Field(&SceneConfig::containment_support_tolerance_m)},
      {"containment_max_bulge", Field(&SceneConfig::containment_max_bulge)},
      {"min_object_points", Field(&SceneConfig::min_object_points)},
      {"reproject_unorganized", Field(&SceneConfig::reproject_unorganized)},
      {"merge_rims", Field(&SceneConfig::merge_rims)},
      {"rim_min_coverage_deg", Field(&SceneConfig::rim_min_coverage_deg)},
  };
  return setters;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

bool Apply(const std::string& assignments, SceneConfig* config) {
  for (const std::string& kv : Split(assignments, ',')) {
    const auto eq = kv.find('=');
    const auto it = Setters().find(kv.substr(0, eq));
    if (eq == std::string::npos || it == Setters().end() ||
        !it->second(*config, kv.substr(eq + 1))) {
      std::fprintf(stderr, "scene_validation: bad setting '%s'\n", kv.c_str());
      return false;
    }
  }
  return true;
}

// LCCP overrides (--lccp key=value,...): ec=1 extended convexity, sc=1 sanity criterion,
// min_size=N, ct=deg concavity tolerance, seed=m seed resolution, voxel=m voxel resolution.
bool ApplyLccp(const std::string& assignments, affordance::tools::LccpOptions* o) {
  for (const std::string& kv : Split(assignments, ',')) {
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const double v = eq == std::string::npos ? 0 : std::atof(kv.c_str() + eq + 1);
    if (key == "ec")
      o->extended_convexity = v != 0;
    else if (key == "sc")
      o->sanity_criterion = v != 0;
    else if (key == "min_size")
      o->min_segment_size = static_cast<unsigned>(v);
    else if (key == "ct")
      o->concavity_tolerance_deg = static_cast<float>(v);
    else if (key == "seed")
      o->seed_resolution = static_cast<float>(v);
    else if (key == "voxel")
      o->voxel_resolution = static_cast<float>(v);
    else {
      std::fprintf(stderr, "scene_validation: bad LCCP setting '%s'\n", kv.c_str());
      return false;
    }
  }
  return true;
}

Method Ours(const std::string& name, const SceneConfig& config) {
  return {name, [config](const Cloud& cloud) {
            affordance::tools::Segments segments;
            auto objects = affordance::core::ExtractObjects(cloud, config);
            if (objects.ok()) {
              for (auto& o : *objects) segments.push_back(std::move(o.indices));
            }
            return segments;
          }};
}

// ---- frames ----
std::vector<Frame> LearnFrames(const std::string& dir) {
  std::vector<Frame> frames;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".pcd") frames.push_back({entry.path().string(), "learn", ""});
  }
  std::sort(frames.begin(), frames.end(),
            [](const Frame& a, const Frame& b) { return a.path < b.path; });
  return frames;
}

std::vector<Frame> ValidationFrames(const std::string& csv) {
  std::vector<Frame> frames;
  const auto table = affordance::core::ReadCsvTable(csv);
  if (!table.ok()) return frames;
  const int file = table->Column({"file"}), group = table->Column({"group"});
  if (file < 0) return frames;
  const std::string folder = affordance::core::FolderOf(csv);
  for (const auto& row : table->rows) {
    if (file >= static_cast<int>(row.fields.size())) continue;
    const std::string g =
        group >= 0 && group < static_cast<int>(row.fields.size()) ? row.fields[group] : "";
    frames.push_back({affordance::core::ResolveAgainst(folder, row.fields[file]), "validation", g});
  }
  return frames;
}

// Crowded scenes, denser than the generator's defaults: more objects on a smaller table, a third
// of them stacked, many set against a box's side, books (flat boxes) and cans lying on boxes.
affordance::core::TabletopSceneConfig CrowdedScene() {
  affordance::core::TabletopSceneConfig c;
  c.min_objects = 6;
  c.max_objects = 14;
  c.table_size = {0.9f, 0.6f};
  c.box_side_min_m = 0.05f;
  c.box_side_max_m = 0.22f;
  c.cylinder_diameter_min_m = 0.05f;
  c.cylinder_diameter_max_m = 0.12f;
  c.cylinder_height_min_m = 0.05f;
  c.stack_probability = 0.35f;
  c.touch_probability = 0.6f;
  c.flat_box_probability = 0.3f;
  c.lying_probability = 0.5f;
  c.paint = true;
  return c;
}

// The crowded scenes with open containers: most round objects are mugs, pots or bowls, and some
// of those hold a ball.
affordance::core::TabletopSceneConfig CrowdedSceneWithContainers() {
  affordance::core::TabletopSceneConfig c = CrowdedScene();
  c.container_probability = 0.7f;
  c.contents_probability = 0.4f;
  return c;
}

// `set` is "synthetic" or "containers".
std::vector<Frame> SyntheticFrames(int count, std::uint64_t seed, const std::string& set) {
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k) {
    frames.push_back({set + "-" + std::to_string(seed + k), set, "", seed + k});
  }
  return frames;
}

// Generated scene with its truth in the mOSD convention (1 the table, object id * 10).
// `kinds`: per id - 1, what the generator placed ("table", "box", "mug", ...).
bool Generate(std::uint64_t seed, bool containers, Cloud* cloud, std::vector<std::string>* kinds) {
  auto scene = affordance::core::GenerateTabletopScene(
      containers ? CrowdedSceneWithContainers() : CrowdedScene(), seed);
  if (!scene.ok()) return false;
  *cloud = std::move(scene->cloud);
  *kinds = std::move(scene->labels);
  // Objects almost hidden (fewer visible points than SceneConfig's min_object_points) are left
  // unlabelled: no method keeps them, as mOSD's annotators left slivers out.
  std::map<std::uint32_t, int> visible;
  for (std::uint32_t l : cloud->label) ++visible[l];
  const int min_points = SceneConfig{}.min_object_points;
  for (std::uint32_t& l : cloud->label) l = l < 2 ? l : visible[l] < min_points ? 0 : 10 * l;
  return true;
}

bool Load(const Frame& frame, Cloud* cloud, std::vector<std::string>* kinds) {
  kinds->clear();
  if (frame.set == "synthetic" || frame.set == "containers")
    return Generate(frame.seed, frame.set == "containers", cloud, kinds);
  auto read = affordance::core::ReadCloudFile(frame.path);
  if (!read.ok() || read->label.size() != read->points.size()) return false;
  *cloud = std::move(read).value();
  for (std::size_t i = 0; i < cloud->points.size(); ++i) {  // truth only where the sensor saw
    if (!cloud->points[i].allFinite()) cloud->label[i] = 0;
  }
  return true;
}

// Side-by-side picture (PPM) of the colour image (when the frame has one), the ground truth and the
// first method's segments, one colour per object, grey for other valid pixels: a diagnostic for
// people.
void DumpPicture(const Cloud& cloud, const affordance::tools::Segments& segments,
                 const std::string& path) {
  const std::size_t w = cloud.width, h = cloud.height;
  if (h < 2) return;
  std::vector<std::uint32_t> ours(cloud.points.size(), 0);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::uint32_t i : segments[s]) ours[i] = static_cast<std::uint32_t>(s + 1);
  }
  auto colour = [](std::uint32_t id, bool valid, unsigned char* rgb) {
    const unsigned hash = id * 2654435761u;
    for (int c = 0; c < 3; ++c) {
      rgb[c] =
          id == 0 ? (valid ? 90 : 0) : static_cast<unsigned char>(64 + ((hash >> (8 * c)) % 192));
    }
  };
  const std::size_t panels = cloud.rgb.size() == cloud.points.size() ? 3 : 2;
  std::ofstream out(path, std::ios::binary);
  out << "P6\n" << panels * w << " " << h << "\n255\n";
  std::vector<unsigned char> row(3 * panels * w);
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t i = y * w + x;
      const bool valid = cloud.points[i].allFinite();
      unsigned char* pixel = &row[3 * x];
      if (panels == 3) {
        for (int c = 0; c < 3; ++c)
          pixel[c] = static_cast<unsigned char>(cloud.rgb[i] >> (16 - 8 * c));
        pixel += 3 * w;
      }
      colour(cloud.label[i] >= 10 ? cloud.label[i] / 10 : 0, valid, pixel);
      colour(ours[i], valid, pixel + 3 * w);
    }
    out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size()));
  }
}

// For --explain: every ground-truth object not recovered or split (two segments holding >= 10% of
// it, the metric's over-segmentation), with what it is (generated frames) and the share of its
// points each segment holds, largest first, and whether that segment also holds another object.
void Explain(const std::string& frame, const Cloud& cloud, const std::vector<std::string>& kinds,
             const affordance::tools::Segments& segments) {
  std::map<std::uint32_t, std::map<std::size_t, int>> held;  // object -> segment -> points
  std::map<std::uint32_t, int> size;
  std::vector<std::map<std::uint32_t, int>> holds(segments.size());
  for (std::uint32_t l : cloud.label)
    if (l >= 10) ++size[l / 10];
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::uint32_t i : segments[s]) {
      const std::uint32_t l = i < cloud.label.size() ? cloud.label[i] : 0;
      if (l >= 10) ++held[l / 10][s], ++holds[s][l / 10];
    }
  }
  for (const auto& [id, n] : size) {
    std::vector<std::pair<int, std::size_t>> shares;
    for (const auto& [s, k] : held[id]) shares.push_back({k, s});
    std::sort(shares.rbegin(), shares.rend());
    const int split = static_cast<int>(std::count_if(
        shares.begin(), shares.end(), [&](const auto& x) { return x.first >= 0.1 * n; }));
    const double iou =
        shares.empty()
            ? 0
            : static_cast<double>(shares[0].first) /
                  static_cast<double>(segments[shares[0].second].size() + n - shares[0].first);
    if (split < 2 && iou >= 0.5) continue;
    std::printf("explain %s object %u %s points %d iou %.2f%s:", frame.c_str(), id,
                id - 1 < kinds.size() ? kinds[id - 1].c_str() : "?", n, iou,
                split >= 2 ? " OVER" : "");
    for (std::size_t k = 0; k < shares.size() && k < 4; ++k) {
      const std::size_t s = shares[k].second;
      std::printf(" [%.0f%% of it, segment %zu pts%s]", 100.0 * shares[k].first / n,
                  segments[s].size(), holds[s].size() > 1 ? " +others" : "");
    }
    std::printf("\n");
  }
}

// CPU time of this thread: one core's cost, unaffected by other processes sharing the machine.
double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// results[method][frame]
using Results = std::vector<std::vector<FrameResult>>;

Results Run(const std::vector<Frame>& frames, const std::vector<Method>& methods, bool per_frame,
            const std::string& dump_dir = "", bool explain = false) {
  Results results(methods.size(), std::vector<FrameResult>(frames.size()));
  for (std::size_t f = 0; f < frames.size(); ++f) {
    Cloud cloud;
    std::vector<std::string> kinds;
    if (!Load(frames[f], &cloud, &kinds)) {
      std::fprintf(stderr, "scene_validation: cannot read %s with labels\n",
                   frames[f].path.c_str());
      std::exit(1);
    }
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const double start = ThreadCpuMs();
      const affordance::tools::Segments segments = methods[m].segment(cloud);
      results[m][f].ms = ThreadCpuMs() - start;
      results[m][f].metrics = affordance::core::EvaluateSegmentation(cloud.label, segments);
      if (m == 0 && !dump_dir.empty()) {
        DumpPicture(cloud, segments,
                    dump_dir + "/" + fs::path(frames[f].path).stem().string() + ".ppm");
      }
      if (m == 0 && explain)
        Explain(fs::path(frames[f].path).filename().string(), cloud, kinds, segments);
    }
    if (per_frame) {
      for (std::size_t m = 0; m < methods.size(); ++m) {
        const SegmentationMetrics& x = results[m][f].metrics;
        std::printf("%-14s %-16s gt %2d pred %2d rec %2d over %d under %d fp %d  iou",
                    methods[m].name.c_str(), fs::path(frames[f].path).filename().c_str(),
                    x.gt_objects, x.predicted, x.recovered, x.over_segmented, x.under_segmented,
                    x.false_positives);
        for (double iou : x.best_iou) std::printf(" %.2f", iou);
        std::printf("\n");
      }
    }
    std::fprintf(stderr, "\r%zu/%zu frames", f + 1, frames.size());
  }
  std::fprintf(stderr, "\n");
  return results;
}

struct Summary {
  SegmentationMetrics total;
  int frames = 0;
  double ms_p50 = 0;
};

Summary Summarise(const std::vector<FrameResult>& r, const std::vector<std::size_t>& which) {
  Summary s;
  std::vector<double> ms;
  for (std::size_t f : which) {
    s.total.Add(r[f].metrics);
    ms.push_back(r[f].ms);
  }
  s.frames = static_cast<int>(which.size());
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    s.ms_p50 = ms[(ms.size() - 1) / 2];
  }
  return s;
}

// Errors the metric counts against a method, for ranking equal recalls.
int Errors(const SegmentationMetrics& m) {
  return m.over_segmented + m.under_segmented + m.false_positives;
}
bool Better(const SegmentationMetrics& a, const SegmentationMetrics& b) {
  if (a.recovered != b.recovered) return a.recovered > b.recovered;
  return Errors(a) < Errors(b);
}

nlohmann::json Json(const Summary& s) {
  return {{"frames", s.frames},
          {"objects", s.total.gt_objects},
          {"recovered", s.total.recovered},
          {"recall_iou50", s.total.recall()},
          {"over_segmented", s.total.over_segmented},
          {"under_segmented", s.total.under_segmented},
          {"false_positives", s.total.false_positives},
          {"ms_p50", s.ms_p50}};
}

// ---- grid search over learn frames, cross-validated by frame ----
std::vector<std::string> GridPoints(const std::vector<std::string>& grids) {
  std::vector<std::string> points = {""};
  for (const std::string& g : grids) {
    const auto eq = g.find('=');
    std::vector<std::string> next;
    for (const std::string& p : points) {
      for (const std::string& v : Split(g.substr(eq + 1), ',')) {
        next.push_back(p + (p.empty() ? "" : ",") + g.substr(0, eq) + "=" + v);
      }
    }
    points.swap(next);
  }
  return points;
}

std::size_t BestOn(const Results& r, const std::vector<std::size_t>& frames) {
  std::size_t best = 0;
  for (std::size_t m = 1; m < r.size(); ++m) {
    if (Better(Summarise(r[m], frames).total, Summarise(r[best], frames).total)) best = m;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string learn_dir, validation_csv, json_path, methods_arg = "ours,tabletop,lccp";
  std::vector<std::string> variants, grids;
  int cv = 0, synthetic = 0, containers = 0;
  std::uint64_t synthetic_seed = 1, container_seed = 2000;
  bool per_frame = false, explain = false;
  std::string dump_dir;
  std::string lccp_settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "scene_validation: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--learn")
      learn_dir = next();
    else if (a == "--validation")
      validation_csv = next();
    else if (a == "--json")
      json_path = next();
    else if (a == "--methods")
      methods_arg = next();
    else if (a == "--variant")
      variants.push_back(next());
    else if (a == "--grid")
      grids.push_back(next());
    else if (a == "--cv")
      cv = std::atoi(next().c_str());
    else if (a == "--synthetic")
      synthetic = std::atoi(next().c_str());
    else if (a == "--seed")
      synthetic_seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--containers")
      containers = std::atoi(next().c_str());
    else if (a == "--container-seed")
      container_seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--lccp")
      lccp_settings = next();
    else if (a == "--dump")
      dump_dir = next();
    else if (a == "--per-frame")
      per_frame = true;
    else if (a == "--explain")
      explain = true;
    else {
      std::fprintf(stderr,
                   "usage: scene_validation --learn DIR --validation FRAMES.csv "
                   "[--json FILE] [--methods ours,tabletop,lccp,lccp_ec_sc] "
                   "[--variant NAME:key=value,...] [--grid key=v1,v2] [--cv K] "
                   "[--synthetic N [--seed S]] [--containers N [--container-seed S]]\n");
      return 2;
    }
  }
  if (learn_dir.empty() || !fs::exists(learn_dir)) {
    std::fprintf(stderr, "scene_validation: --learn DIR (the mOSD learn frames) is required\n");
    return 1;
  }
  std::vector<Frame> learn = LearnFrames(learn_dir);  // the tuning set
  for (const std::vector<Frame>& generated :
       {SyntheticFrames(synthetic, synthetic_seed, "synthetic"),
        SyntheticFrames(containers, container_seed, "containers")})
    learn.insert(learn.end(), generated.begin(), generated.end());
  nlohmann::json out;
  SceneConfig chosen;  // the defaults, or the grid's choice on learn frames
  if (!grids.empty()) {
    const std::vector<std::string> points = GridPoints(grids);
    std::vector<Method> candidates;
    for (const std::string& p : points) {
      SceneConfig c;
      if (!Apply(p, &c)) return 2;
      candidates.push_back(Ours(p, c));
    }
    const Results r = Run(learn, candidates, false);
    std::vector<std::size_t> all(learn.size());
    for (std::size_t f = 0; f < all.size(); ++f) all[f] = f;
    std::printf(
        "grid on %zu tuning frames (learn + synthetic + containers)\n| setting | recall@0.5 | over "
        "| under | FP "
        "| ms p50 |\n"
        "|---|---:|---:|---:|---:|---:|\n",
        learn.size());
    for (std::size_t m = 0; m < points.size(); ++m) {
      const Summary s = Summarise(r[m], all);
      std::printf("| %s | %.3f | %d | %d | %d | %.1f |\n", points[m].c_str(), s.total.recall(),
                  s.total.over_segmented, s.total.under_segmented, s.total.false_positives,
                  s.ms_p50);
      out["grid"][points[m]] = Json(s);
    }
    if (cv > 1) {
      SegmentationMetrics held_out;
      for (int k = 0; k < cv; ++k) {
        std::vector<std::size_t> train, test;
        for (std::size_t f = 0; f < learn.size(); ++f) {
          (static_cast<int>(f % cv) == k ? test : train).push_back(f);
        }
        const std::size_t pick = BestOn(r, train);
        held_out.Add(Summarise(r[pick], test).total);
        std::printf("fold %d picks %s\n", k, points[pick].c_str());
        out["cv_picks"].push_back(points[pick]);
      }
      std::printf("cross-validated tuning recall@0.5 %.3f (over %d under %d FP %d)\n",
                  held_out.recall(), held_out.over_segmented, held_out.under_segmented,
                  held_out.false_positives);
      out["cv_recall_iou50"] = held_out.recall();
    }
    const std::size_t best = BestOn(r, all);
    std::printf("chosen on all tuning frames: %s\n", points[best].c_str());
    out["chosen"] = points[best];
    Apply(points[best], &chosen);
  }

  std::vector<Method> methods;
  for (const std::string& m : Split(methods_arg, ',')) {
    if (m == "ours")
      methods.push_back(Ours("ours", chosen));
    else if (m == "tabletop") {
      methods.push_back({"pcl_tabletop", [chosen](const Cloud& c) {
                           return affordance::tools::PclTabletop(c, chosen);
                         }});
    } else if (m == "lccp") {
      affordance::tools::LccpOptions lccp;
      if (!ApplyLccp(lccp_settings, &lccp)) return 2;
      methods.push_back({"pcl_lccp", [chosen, lccp](const Cloud& c) {
                           return affordance::tools::PclLccp(c, chosen, lccp);
                         }});
    } else if (m == "lccp_ec_sc") {  // the flags Stein et al. recommend
      affordance::tools::LccpOptions lccp;
      lccp.extended_convexity = lccp.sanity_criterion = true;
      methods.push_back({"pcl_lccp_ec_sc", [chosen, lccp](const Cloud& c) {
                           return affordance::tools::PclLccp(c, chosen, lccp);
                         }});
    } else {
      std::fprintf(stderr, "scene_validation: unknown method %s\n", m.c_str());
      return 2;
    }
  }
  for (const std::string& v : variants) {
    const auto colon = v.find(':');
    SceneConfig c = chosen;
    if (colon == std::string::npos || !Apply(v.substr(colon + 1), &c)) return 2;
    methods.push_back(Ours(v.substr(0, colon), c));
  }
  std::vector<Frame> frames = learn;
  if (!validation_csv.empty()) {
    const std::vector<Frame> validation = ValidationFrames(validation_csv);
    frames.insert(frames.end(), validation.begin(), validation.end());
  }
  const Results r = Run(frames, methods, per_frame, dump_dir, explain);
  // Sets: learn, synthetic, containers, validation, then each validation group in order of
  // appearance.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> sets = {
      {"learn", {}}, {"synthetic", {}}, {"containers", {}}, {"validation", {}}};
  const std::size_t named_sets = sets.size();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::find_if(sets.begin(), sets.end(), [&](const auto& s) {
      return s.first == frames[f].set;
    })->second.push_back(f);
    if (frames[f].group.empty()) continue;
    auto it = std::find_if(sets.begin() + named_sets, sets.end(),
                           [&](const auto& s) { return s.first == frames[f].group; });
    if (it == sets.end()) {
      sets.push_back({frames[f].group, {}});
      it = sets.end() - 1;
    }
    it->second.push_back(f);
  }
  std::printf(
      "| method | frames | objects | recall@0.5 | over | under | FP | ms/frame p50 |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [set, which] : sets) {
    if (which.empty()) continue;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const Summary s = Summarise(r[m], which);
      std::printf("| %s | %s (%d) | %d | %.3f | %d | %d | %d | %.1f |\n", methods[m].name.c_str(),
                  set.c_str(), s.frames, s.total.gt_objects, s.total.recall(),
                  s.total.over_segmented, s.total.under_segmented, s.total.false_positives,
                  s.ms_p50);
      out["methods"][methods[m].name][set] = Json(s);
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
