#include "config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace affordance::config {
namespace {

using core::Status;
using core::StatusOr;

// Reads one YAML mapping, remembering which keys were consumed so that the rest can be reported
// as unknown. The first error wins; later reads become no-ops.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string path, Status* error)
      : node_(std::move(node)), path_(std::move(path)), error_(error) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) Fail(path_, "expected a mapping");
  }

  template <typename T>
  void Read(const char* key, T* out, const char* expected) {
    YAML::Node value = Take(key);
    if (!value) return;
    try {
      if (!value.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
        if (!value.Scalar().empty() && value.Scalar()[0] == '-') {
          throw YAML::Exception(YAML::Mark::null_mark(), "negative");
        }
      }
      *out = value.as<T>();
    } catch (const YAML::Exception&) {
      Fail(Path(key), std::string("expected ") + expected);
    }
  }
  void Int(const char* key, int* out) { Read(key, out, "an integer"); }
  void Unsigned(const char* key, unsigned* out) { Read(key, out, "a non-negative integer"); }
  void Size(const char* key, std::size_t* out) { Read(key, out, "a non-negative integer"); }
  void Float(const char* key, float* out) { Read(key, out, "a number"); }
  void Double(const char* key, double* out) { Read(key, out, "a number"); }
  void Bool(const char* key, bool* out) { Read(key, out, "true or false"); }
  void String(const char* key, std::string* out) { Read(key, out, "a string"); }

  void StringList(const char* key, std::vector<std::string>* out) {
    YAML::Node value = Take(key);
    if (!value) return;
    try {
      if (!value.IsSequence()) throw YAML::Exception(YAML::Mark::null_mark(), "not a list");
      out->clear();
      for (const auto& item : value) out->push_back(item.as<std::string>());
    } catch (const YAML::Exception&) {
      Fail(Path(key), "expected a list of strings");
    }
  }

  void Vector3(const char* key, Eigen::Vector3f* out) {
    YAML::Node value = Take(key);
    if (!value) return;
    if (!value.IsSequence() || value.size() != 3) {
      Fail(Path(key), "expected a list of 3 numbers");
      return;
    }
    try {
      for (int i = 0; i < 3; ++i) (*out)[i] = value[i].as<float>();
    } catch (const YAML::Exception&) {
      Fail(Path(key), "expected a list of 3 numbers");
    }
  }

  // A nested mapping; absent -> a reader over nothing (all reads keep defaults).
  MapReader Child(const char* key) { return MapReader(Take(key), Path(key), error_); }
  bool Has(const char* key) const { return node_ && node_.IsMap() && node_[key]; }

  // Reports the first key that was never read.
  void Finish() {
    if (!error_->ok() || !node_ || !node_.IsMap()) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      if (!consumed_.count(key)) {
        Fail(Path(key.c_str()), "unknown key");
        return;
      }
    }
  }

  const std::string& path() const { return path_; }
  void Fail(const std::string& path, const std::string& message) {
    if (error_->ok()) *error_ = core::InvalidArgument((path.empty() ? "" : path + ": ") + message);
  }

 private:
  YAML::Node Take(const char* key) {
    if (!error_->ok() || !node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    consumed_.insert(key);
    YAML::Node value = node_[key];
    if (!value || value.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return value;
  }
  std::string Path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node node_;
  std::string path_;
  Status* error_;
  std::set<std::string> consumed_;
};

void ReadLimits(MapReader m, server::Limits* l) {
  m.Size("max_cloud_bytes", &l->max_cloud_bytes);
  m.Size("max_points", &l->max_points);
  m.Int("max_concurrent_requests", &l->max_concurrent_requests);
  m.Int("max_labels", &l->max_labels);
  m.Int("max_label_length", &l->max_label_length);
  m.Int("shutdown_grace_s", &l->shutdown_grace_s);
  m.Int("max_concurrent_per_peer", &l->max_concurrent_per_peer);
  m.Int("max_connections", &l->max_connections);
  m.Int("connection_silent_timeout_ms", &l->connection_silent_timeout_ms);
  m.Int("connection_idle_ms", &l->connection_idle_ms);
  m.Finish();
}

void ReadSecurity(MapReader m, server::SecurityConfig* s) {
  m.String("write_token_file", &s->write_token_file);
  m.String("read_token_file", &s->read_token_file);
  m.String("tls_cert_file", &s->tls_cert_file);
  m.String("tls_key_file", &s->tls_key_file);
  m.String("tls_client_ca_file", &s->tls_client_ca_file);
  m.StringList("read_token_rights", &s->read_token_rights);
  m.StringList("write_token_rights", &s->write_token_rights);
  m.Finish();
}

void ReadMetrics(MapReader m, server::MetricsConfig* c) {
  m.String("listen", &c->listen);
  m.Finish();
}

void ReadPostgres(MapReader m, server::PostgresStoreConfig* c) {
  m.Int("statement_timeout_ms", &c->statement_timeout_ms);
  m.Int("max_connections", &c->max_connections);
  m.Int("connect_timeout_s", &c->connect_timeout_s);
  m.Finish();
}

void ReadPreprocess(MapReader m, core::PreprocessConfig* p) {
  m.Float("voxel_leaf_m", &p->voxel_leaf_m);
  m.Bool("remove_outliers", &p->remove_outliers);
  m.Int("outlier_neighbours", &p->outlier_neighbours);
  m.Float("outlier_stddev", &p->outlier_stddev);
  if (m.Has("crop")) {
    core::CropBox box;
    MapReader crop = m.Child("crop");
    crop.Vector3("min_m", &box.min_m);
    crop.Vector3("max_m", &box.max_m);
    crop.Finish();
    p->crop = box;
  }
  m.Float("max_abs_coordinate_m", &p->max_abs_coordinate_m);
  m.Float("max_extent_m", &p->max_extent_m);
  m.Size("min_points", &p->min_points);
  m.Size("max_points", &p->max_points);
  m.Finish();
}

void ReadPrimGeom(MapReader m, core::PrimGeomConfig* p) {
  // `preset: study` starts from the study's settings (Section 4.2.2); keys below override.
  std::string preset;
  m.String("preset", &preset);
  if (preset == "study") {
    *p = core::StudyPrimGeomConfig();
  } else if (!preset.empty() && preset != "default") {
    m.Fail(m.path() + ".preset", "expected default or study");
  }
  m.Float("cluster_tolerance_m", &p->cluster_tolerance_m);
  m.Int("min_cluster_points", &p->min_cluster_points);
  m.Int("max_cluster_points", &p->max_cluster_points);
  m.Int("max_primitives_per_cluster", &p->max_primitives_per_cluster);
  m.Int("min_primitive_points", &p->min_primitive_points);
  m.Int("ransac_iterations", &p->ransac_iterations);
  m.Float("distance_threshold_m", &p->distance_threshold_m);
  m.Float("normal_distance_weight", &p->normal_distance_weight);
  m.Bool("plane_uses_normals", &p->plane_uses_normals);
  m.Bool("sphere_uses_normals", &p->sphere_uses_normals);
  m.Int("normal_neighbours", &p->normal_neighbours);
  m.Unsigned("random_seed", &p->random_seed);
  m.Int("ransac_preview_points", &p->ransac_preview_points);
  m.Float("max_plane_area_m2", &p->max_plane_area_m2);
  m.Float("max_radius_m", &p->max_radius_m);
  m.Float("max_cone_volume_m3", &p->max_cone_volume_m3);
  m.Float("simpler_model_margin", &p->simpler_model_margin);
  m.Bool("reject_implausible_shapes", &p->reject_implausible_shapes);
  m.Float("max_radius_to_extent", &p->max_radius_to_extent);
  m.Float("min_cone_half_angle_rad", &p->min_cone_half_angle_rad);
  m.Float("max_cone_half_angle_rad", &p->max_cone_half_angle_rad);
  m.Float("max_apex_to_extent", &p->max_apex_to_extent);
  m.Finish();
}

void ReadDescriptor(MapReader m, core::DescriptorConfig* d) {
  m.Int("pair_samples", &d->pair_samples);
  m.Unsigned("random_seed", &d->random_seed);
  m.Bool("absolute_size", &d->absolute_size);
  m.Finish();
}

void ReadSurfaceSplit(MapReader m, core::SurfaceSplitConfig* c) {
  m.Bool("enabled", &c->enabled);
  m.Int("normal_window_px", &c->normal_window_px);
  m.Float("max_normal_angle_deg", &c->max_normal_angle_deg);
  m.Float("jump_sigmas", &c->jump_sigmas);
  m.Float("axial_sigma_at_1m_m", &c->axial_sigma_at_1m_m);
  m.Int("border_px", &c->border_px);
  m.Float("box_margin_m", &c->box_margin_m);
  m.Size("min_object_points", &c->min_object_points);
  m.Finish();
}

void ReadIsolation(MapReader m, core::IsolationConfig* c) {
  m.Bool("enabled", &c->enabled);
  m.Int("max_planes", &c->max_planes);
  m.Int("max_background_planes", &c->max_background_planes);
  m.Float("plane_distance_m", &c->plane_distance_m);
  m.Int("plane_iterations", &c->plane_iterations);
  m.Float("min_plane_fraction", &c->min_plane_fraction);
  m.Float("footprint_quantile", &c->footprint_quantile);
  m.Float("surround_margin_m", &c->surround_margin_m);
  m.Float("min_side_share", &c->min_side_share);
  m.Int("min_surround_sides", &c->min_surround_sides);
  m.Int("interior_surround_sides", &c->interior_surround_sides);
  m.Int("sensor_side_surround_sides", &c->sensor_side_surround_sides);
  m.Float("min_object_to_plane", &c->min_object_to_plane);
  m.Bool("drop_beyond_plane", &c->drop_beyond_plane);
  m.Float("cluster_tolerance_m", &c->cluster_tolerance_m);
  std::string pick;
  m.String("pick", &pick);
  if (pick == "centred") {
    c->pick = core::IsolationPick::kCentred;
  } else if (pick == "largest") {
    c->pick = core::IsolationPick::kLargest;
  } else if (!pick.empty()) {
    m.Fail(m.path() + ".pick", "unknown pick '" + pick + "' (largest, centred)");
  }
  m.Float("min_cluster_fraction", &c->min_cluster_fraction);
  m.Bool("keep_interior", &c->keep_interior);
  m.Float("border_margin_m", &c->border_margin_m);
  m.Size("min_object_points", &c->min_object_points);
  m.Unsigned("random_seed", &c->seed);
  ReadSurfaceSplit(m.Child("surfaces"), &c->surfaces);
  m.Finish();
}

void ReadLargeObjects(MapReader m, core::LargeObjectProfile* l) {
  m.Bool("enabled", &l->enabled);
  m.Float("min_extent_m", &l->min_extent_m);
  m.Float("voxel_leaf_m", &l->voxel_leaf_m);
  m.Int("max_background_planes", &l->max_background_planes);
  m.Bool("absolute_size", &l->absolute_size);
  m.Bool("surface_split", &l->surface_split);
  m.Float("crop_box_margin_m", &l->crop_box_margin_m);
  m.Finish();
}

void ReadIcp(MapReader m, core::IcpConfig* c) {
  m.Int("max_iterations", &c->max_iterations);
  m.Float("max_correspondence_distance_m", &c->max_correspondence_distance_m);
  m.Float("transformation_epsilon", &c->transformation_epsilon);
  m.Float("inlier_distance_m", &c->inlier_distance_m);
  m.Bool("principal_axes_start", &c->principal_axes_start);
  m.Int("max_source_points", &c->max_source_points);
  m.Finish();
}

void ReadSimilarityKind(MapReader& m, const char* key, core::SimilarityKind* out) {
  std::string name;
  m.String(key, &name);
  if (name.empty()) return;
  auto kind = core::ParseSimilarityKind(name);
  if (!kind) {
    m.Fail(m.path() + "." + key, "unknown similarity '" + name +
                                     "' (icp, primgeom-count, primgeom-types, "
                                     "primgeom-heuristic, descriptor, cascade)");
    return;
  }
  *out = *kind;
}

void ReadOpenSet(MapReader m, core::OpenSetConfig* o) {
  m.Bool("enabled", &o->enabled);
  m.Int("novelty_neighbours", &o->novelty_neighbours);
  m.Double("novelty_quantile", &o->novelty_quantile);
  m.Double("novelty_factor", &o->novelty_factor);
  m.Bool("per_label_scale", &o->per_label_scale);
  m.Double("min_agreement", &o->min_agreement);
  m.Double("min_confidence", &o->min_confidence);
  m.Double("novel_weight", &o->novel_weight);
  m.Double("novelty_gate_slope", &o->novelty_gate_slope);
  m.Double("novelty_gate_centre", &o->novelty_gate_centre);
  m.Bool("surface_test", &o->surface_test);
  m.Double("surface_quantile", &o->surface_quantile);
  m.Finish();
}

void ReadReview(MapReader m, server::ReviewConfig* r) {
  m.Bool("enabled", &r->enabled);
  m.Int("max_entries", &r->max_entries);
  m.Size("max_bytes", &r->max_bytes);
  m.Double("confidence_below", &r->confidence_below);
  m.Finish();
}

void ReadLearner(MapReader m, core::LearnerConfig* l) {
  std::string learner;
  m.String("learner", &learner);
  if (!learner.empty()) {
    auto kind = core::ParseLearnerKind(learner);
    if (!kind) {
      m.Fail(m.path() + ".learner", "unknown learner '" + learner + "' (ib1, ib2, ib3, knn)");
    } else {
      l->learner = *kind;
    }
  }
  ReadSimilarityKind(m, "similarity", &l->similarity);
  ReadSimilarityKind(m, "rerank", &l->rerank);
  m.Int("shortlist", &l->shortlist);
  m.Bool("fuse_descriptor", &l->fuse_descriptor);
  m.Int("k", &l->k);
  m.Bool("distance_weighted", &l->distance_weighted);
  m.Double("ib3_accept_z", &l->ib3_accept_z);
  m.Double("ib3_drop_z", &l->ib3_drop_z);
  m.Unsigned("random_seed", &l->random_seed);
  m.Int("threads", &l->threads);
  MapReader s = m.Child("similarity_config");
  ReadIcp(s.Child("icp"), &l->similarity_config.icp);
  s.Float("icp_error_scale_m", &l->similarity_config.icp_error_scale_m);
  s.Bool("optimal_pairing", &l->similarity_config.optimal_pairing);
  s.Bool("size_weighted_pairing", &l->similarity_config.size_weighted_pairing);
  s.Float("primgeom_match_distance_m", &l->similarity_config.primgeom_match_distance_m);
  s.Float("descriptor_scale", &l->similarity_config.descriptor_scale);
  s.Finish();
  m.Finish();
}

void ReadScene(MapReader m, core::SceneConfig* s) {
  m.Float("max_depth_m", &s->max_depth_m);
  m.Float("voxel_size_m", &s->voxel_size_m);
  MapReader support = m.Child("support");
  support.Float("distance_m", &s->plane_distance_m);
  support.Int("iterations", &s->plane_iterations);
  support.Float("min_fraction", &s->min_plane_fraction);
  support.Vector3("up_hint", &s->up_hint);
  support.Float("max_tilt_deg", &s->max_support_tilt_deg);
  support.Int("max_candidates", &s->max_plane_candidates);
  support.Float("min_height_m", &s->min_height_m);
  support.Float("max_height_m", &s->max_height_m);
  support.Bool("restrict_to_hull", &s->restrict_to_support_hull);
  support.Float("hull_margin_m", &s->hull_margin_m);
  support.Finish();
  MapReader cluster = m.Child("clustering");
  cluster.Float("tolerance_m", &s->cluster_tolerance_m);
  cluster.Float("max_colour_distance", &s->max_colour_distance);
  cluster.Bool("split_concave", &s->split_concave);
  cluster.Float("normal_radius_m", &s->normal_radius_m);
  cluster.Float("smooth_angle_deg", &s->smooth_angle_deg);
  cluster.Float("curvature_threshold", &s->curvature_threshold);
  cluster.Float("concave_angle_deg", &s->concave_angle_deg);
  cluster.Int("junction_strip_hops", &s->junction_strip_hops);
  cluster.Int("min_segment_voxels", &s->min_segment_voxels);
  cluster.Float("depth_edge_sigmas", &s->depth_edge_sigmas);
  cluster.Float("depth_edge_fraction", &s->depth_edge_fraction);
  cluster.Bool("absorb_by_colour", &s->absorb_by_colour);
  cluster.Float("junction_colour_distance", &s->junction_colour_distance);
  cluster.Bool("junction_chromaticity", &s->junction_chromaticity);
  cluster.Float("junction_colour_convex_deg", &s->junction_colour_convex_deg);
  cluster.Finish();
  MapReader occlusion = m.Child("occlusion");
  occlusion.Bool("merge", &s->merge_occluded);
  occlusion.Float("occluder_margin_m", &s->occluder_margin_m);
  occlusion.Float("depth_step_m", &s->occlusion_depth_step_m);
  occlusion.Float("depth_slope", &s->occlusion_depth_slope);
  occlusion.Int("max_gap_pixels", &s->occlusion_max_gap_pixels);
  occlusion.Int("min_votes", &s->occlusion_min_votes);
  occlusion.Float("max_bend_deg", &s->occlusion_max_bend_deg);
  occlusion.Float("support_tolerance_m", &s->occlusion_support_tolerance_m);
  occlusion.Finish();
  MapReader containment = m.Child("containment");
  containment.Bool("merge", &s->merge_contained);
  containment.Float("fraction", &s->containment_fraction);
  containment.Float("margin_m", &s->containment_margin_m);
  containment.Float("support_tolerance_m", &s->containment_support_tolerance_m);
  containment.Float("max_bulge", &s->containment_max_bulge);
  containment.Finish();
  MapReader rim = m.Child("rim");
  rim.Bool("merge", &s->merge_rims);
  rim.Float("min_coverage_deg", &s->rim_min_coverage_deg);
  rim.Finish();
  m.Bool("reproject_unorganized", &s->reproject_unorganized);
  m.Int("min_object_points", &s->min_object_points);
  m.Int("max_object_points", &s->max_object_points);
  m.Unsigned("random_seed", &s->seed);
  m.Finish();
}

void ReadFusion(MapReader m, core::ViewFusionConfig* f) {
  m.Size("max_views", &f->max_views);
  m.Float("registration_leaf_m", &f->registration_leaf_m);
  m.Float("merge_leaf_m", &f->merge_leaf_m);
  m.Float("min_overlap", &f->min_overlap);
  m.Float("inlier_distance_m", &f->overlap.inlier_distance_m);
  m.Finish();
}

void ReadCapture(MapReader m, server::CaptureConfig* c) {
  m.Bool("enabled", &c->enabled);
  m.Int("device_index", &c->device_index);
  m.Bool("with_rgb", &c->with_rgb);
  m.Int("frames", &c->frames);
  m.Int("max_frames", &c->max_frames);
  m.Int("frame_timeout_ms", &c->frame_timeout_ms);
  m.Int("max_wait_ms", &c->max_wait_ms);
  m.Float("min_valid_fraction", &c->min_valid_fraction);
  MapReader k = m.Child("intrinsics");
  k.Float("fx", &c->intrinsics.fx);
  k.Float("fy", &c->intrinsics.fy);
  k.Float("cx", &c->intrinsics.cx);
  k.Float("cy", &c->intrinsics.cy);
  k.Finish();
  m.Finish();
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  if (path.find("://") != std::string::npos) return path;  // a URI (a PostgreSQL store)
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

StatusOr<server::DaemonConfig> ParseDaemonConfig(const std::string& yaml_text,
                                                 const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(std::string("YAML syntax: ") + e.what());
  }
  server::DaemonConfig config;
  Status error;
  MapReader top(root, "", &error);
  top.String("listen", &config.listen);
  top.String("store", &config.store_path);
  top.String("seed_manifest", &config.seed_manifest);
  top.String("backup_directory", &config.backup_directory);
  top.Int("server_threads", &config.server_threads);
  top.String("log_level", &config.log_level);
  ReadLimits(top.Child("limits"), &config.limits);
  ReadSecurity(top.Child("security"), &config.security);
  ReadMetrics(top.Child("metrics"), &config.metrics);
  MapReader pipeline = top.Child("pipeline");
  ReadPreprocess(pipeline.Child("preprocess"), &config.pipeline.preprocess);
  ReadPrimGeom(pipeline.Child("primgeom"), &config.pipeline.primgeom);
  ReadDescriptor(pipeline.Child("descriptor"), &config.pipeline.descriptor);
  ReadIsolation(pipeline.Child("isolation"), &config.pipeline.isolation);
  ReadLargeObjects(pipeline.Child("large_objects"), &config.pipeline.large_objects);
  pipeline.Finish();
  ReadLearner(top.Child("learner"), &config.learner);
  ReadScene(top.Child("scene"), &config.scene);
  ReadFusion(top.Child("fusion"), &config.fusion);
  ReadCapture(top.Child("capture"), &config.capture);
  ReadOpenSet(top.Child("open_set"), &config.open_set);
  ReadReview(top.Child("review"), &config.review);
  ReadPostgres(top.Child("postgresql"), &config.postgresql);
  top.Finish();
  AFF_RETURN_IF_ERROR(error);
  config.store_path = Resolve(base_dir, config.store_path);
  config.seed_manifest = Resolve(base_dir, config.seed_manifest);
  config.backup_directory = Resolve(base_dir, config.backup_directory);
  server::SecurityConfig& sec = config.security;
  for (std::string* file : {&sec.write_token_file, &sec.read_token_file, &sec.tls_cert_file,
                            &sec.tls_key_file, &sec.tls_client_ca_file}) {
    *file = Resolve(base_dir, *file);
  }
  return config;
}

StatusOr<server::DaemonConfig> LoadDaemonConfigFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot read config file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  StatusOr<server::DaemonConfig> config = ParseDaemonConfig(text.str(), base);
  if (!config.ok()) {
    return Status(config.status().code(), path + ": " + config.status().message());
  }
  return config;
}

bool IsLoopbackAddress(const std::string& address) {
  for (const char* prefix : {"127.", "localhost:", "[::1]:", "unix:"}) {
    if (address.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

std::vector<std::string> DaemonConfigWarnings(const server::DaemonConfig& c) {
  std::vector<std::string> warnings;
  if (IsLoopbackAddress(c.listen)) return warnings;
  const server::SecurityConfig& sec = c.security;
  const bool tokens = !sec.write_token_file.empty() || !sec.read_token_file.empty();
  const bool systemd_credentials = std::getenv("CREDENTIALS_DIRECTORY") != nullptr;
  if (!tokens && !systemd_credentials) {
    warnings.push_back("listen " + c.listen +
                       " is reachable from other machines and no token is configured: anyone "
                       "who reaches it can teach, forget and use the camera; set "
                       "security.write_token_file (and read_token_file)");
  } else if (sec.tls_cert_file.empty()) {
    warnings.push_back("tokens travel in plaintext on " + c.listen +
                       ": configure security.tls_cert_file");
  }
  return warnings;
}

}  // namespace affordance::config
