// foreign_views: builds a set of foreign objects (neither boxes nor cylinders) for the open-set
// evaluation, as `file,label` manifests whose label is the reserved `unknown`.
//
//  - Synthetic single views (SYNTHETIC data): spheres, cones, square pyramids, tori, L-brackets
//    and ellipsoids of tabletop size, standing on a table, seen by a Kinect-like camera 0.8-1.3 m
//    away looking down 30-55 degrees. The surface is sampled densely and z-buffered at Kinect v1
//    resolution (f = 525 px), so self-occlusion is that of a real single view; depth noise
//    grows with the square of the range (sigma = 1.5 mm at 1 m).
//  - PCL's clouds in FIXTURES (real scans: bunny, car, people, office and table frames),
//    rescaled so that their largest extent is 0.12, 0.20 and 0.30 m, placed 1 m in front of the
//    camera, plus each organized frame as it is (a whole frame handed over as one object).
//
// Each synthetic view is also written as a detector-style crop (crops_tune.csv, crops_holdout.csv,
// same split): the same object and camera with a table (z = 0) around it, every point of that
// view inside the object's own axis-aligned box (camera frame) grown by 3 cm, as `eval --crops`
// crops the mOSD frames. Its noise has its own random stream, so the clean sets do not change.
//
// Shapes and fixtures are split between the two manifests: tune.csv (sphere, cone, pyramid; car,
// person, office) may be used to choose thresholds, holdout.csv (torus, bracket, ellipsoid;
// bunny, five_people, table scene, room scan, template) never is. third.csv holds a third family
// of generated shapes neither uses (superquadrics, capsules, wedges; single views only), for
// tuning second tests on foreign objects unlike the tuning set's.
//
// usage: foreign_views OUT_DIR FIXTURES_DIR [--views N] [--seed S]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"

namespace {

using affordance::core::Cloud;
using affordance::core::Point;
using affordance::core::Points;
using Rng = std::mt19937;

constexpr float kPi = 3.14159265358979f;

float Uniform(Rng& rng, float lo, float hi) {
  return std::uniform_real_distribution<float>(lo, hi)(rng);
}

// Surface samples of a shape in its own frame (z up, resting on z = 0), about `count` points.
using ShapeSampler = std::function<Points(Rng&, int count)>;

Points Sphere(Rng& rng, int count) {
  const float r = Uniform(rng, 0.035f, 0.10f);
  Points out;
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < count; ++i) {
    Point p(n(rng), n(rng), n(rng));
    out.push_back(p.normalized() * r + Point(0, 0, r));
  }
  return out;
}

Points Cone(Rng& rng, int count) {
  const float r = Uniform(rng, 0.035f, 0.08f), h = Uniform(rng, 0.08f, 0.20f);
  const float slant = std::sqrt(r * r + h * h), side = kPi * r * slant, base = kPi * r * r;
  Points out;
  for (int i = 0; i < count; ++i) {
    const float a = Uniform(rng, 0, 2 * kPi);
    if (Uniform(rng, 0, side + base) < side) {
      const float t = std::sqrt(Uniform(rng, 0, 1));  // area-uniform along the slant
      out.emplace_back(t * r * std::cos(a), t * r * std::sin(a), h * (1 - t));
    } else {
      const float t = r * std::sqrt(Uniform(rng, 0, 1));
      out.emplace_back(t * std::cos(a), t * std::sin(a), 0.f);
    }
  }
  return out;
}

Points Pyramid(Rng& rng, int count) {
  const float s = Uniform(rng, 0.05f, 0.10f), h = Uniform(rng, 0.08f, 0.18f);
  const Point apex(0, 0, h);
  const Point corners[4] = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
  Points out;
  for (int i = 0; i < count; ++i) {
    const int face = std::uniform_int_distribution<int>(0, 4)(rng);
    float u = Uniform(rng, 0, 1), v = Uniform(rng, 0, 1);
    if (face == 4) {
      out.emplace_back(Uniform(rng, -s, s), Uniform(rng, -s, s), 0.f);
      continue;
    }
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Point& a = corners[face];
    const Point& b = corners[(face + 1) % 4];
    out.push_back(a + u * (b - a) + v * (apex - a));
  }
  return out;
}

Points Torus(Rng& rng, int count) {
  const float tube = Uniform(rng, 0.012f, 0.03f), ring = Uniform(rng, 0.045f, 0.09f);
  Points out;
  while (static_cast<int>(out.size()) < count) {
    const float u = Uniform(rng, 0, 2 * kPi), v = Uniform(rng, 0, 2 * kPi);
    // Area-uniform: accept with probability proportional to the local radius.
    if (Uniform(rng, 0, ring + tube) > ring + tube * std::cos(v)) continue;
    const float rho = ring + tube * std::cos(v);
    out.emplace_back(rho * std::cos(u), rho * std::sin(u), tube + tube * std::sin(v));
  }
  return out;
}

// Two thin plates at right angles (an angle bracket), lying or standing.
Points Bracket(Rng& rng, int count) {
  const float len = Uniform(rng, 0.08f, 0.20f), width = Uniform(rng, 0.03f, 0.08f);
  const float leg = Uniform(rng, 0.05f, 0.15f), t = 0.004f;
  Points out;
  for (int i = 0; i < count; ++i) {
    const float w = Uniform(rng, 0, width), side = Uniform(rng, -t, t);
    if (Uniform(rng, 0, len + leg) < len)
      out.emplace_back(Uniform(rng, 0, len), w, t + side);
    else
      out.emplace_back(t + side, w, Uniform(rng, 0, leg));
  }
  return out;
}

Points Ellipsoid(Rng& rng, int count) {
  const Point axes(Uniform(rng, 0.04f, 0.12f), Uniform(rng, 0.025f, 0.06f),
                   Uniform(rng, 0.02f, 0.05f));
  Points out;
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < count; ++i) {
    const Point p = Point(n(rng), n(rng), n(rng)).normalized();
    out.push_back(p.cwiseProduct(axes) + Point(0, 0, axes.z()));
  }
  return out;
}

// A third family, used by neither the tuning nor the held-out set (third.csv): shapes the data
// lacks, generated to tune second tests on foreign objects unlike both (SYNTHETIC).
// A superquadric (|x/a|^(2/e) + |y/b|^(2/e) + |z/c|^(2/e) = 1, one exponent for every axis):
// e < 1 a rounded box, e = 1 an ellipsoid, e > 1 a pinched blob.
Points Superquadric(Rng& rng, int count) {
  const Point axes(Uniform(rng, 0.03f, 0.09f), Uniform(rng, 0.03f, 0.08f),
                   Uniform(rng, 0.025f, 0.07f));
  const float e = Uniform(rng, 0.4f, 1.8f);
  auto signed_power = [](float v, float power) {
    return std::copysign(std::pow(std::abs(v), power), v);
  };
  Points out;
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < count; ++i) {
    const Point d = Point(n(rng), n(rng), n(rng)).normalized();
    // The surface point along direction d: scale so that the implicit function is 1.
    const Point u(signed_power(d.x(), e), signed_power(d.y(), e), signed_power(d.z(), e));
    out.push_back(u.cwiseProduct(axes) + Point(0, 0, axes.z()));
  }
  return out;
}

// A cylinder with hemispherical ends, its axis horizontal (a pill lying down).
Points Capsule(Rng& rng, int count) {
  const float r = Uniform(rng, 0.02f, 0.05f), len = Uniform(rng, 0.04f, 0.14f);
  const float side = 2 * kPi * r * len, caps = 4 * kPi * r * r;
  Points out;
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < count; ++i) {
    if (Uniform(rng, 0, side + caps) < side) {
      const float a = Uniform(rng, 0, 2 * kPi);
      out.emplace_back(Uniform(rng, -len / 2, len / 2), r * std::cos(a), r + r * std::sin(a));
    } else {
      const Point d = Point(n(rng), n(rng), n(rng)).normalized() * r;
      out.emplace_back(d.x() + std::copysign(len / 2, d.x()), d.y(), r + d.z());
    }
  }
  return out;
}

// A triangular prism (a door wedge): a right triangle of run x rise, `width` deep.
Points Wedge(Rng& rng, int count) {
  const float run = Uniform(rng, 0.08f, 0.20f), rise = Uniform(rng, 0.03f, 0.10f);
  const float width = Uniform(rng, 0.04f, 0.10f), slope = std::hypot(run, rise);
  const float faces[5] = {run * width, rise * width, slope * width, run * rise / 2, run * rise / 2};
  const float total = faces[0] + faces[1] + faces[2] + faces[3] + faces[4];
  Points out;
  for (int i = 0; i < count; ++i) {
    float pick = Uniform(rng, 0, total);
    int face = 0;
    while (face < 4 && pick > faces[face]) pick -= faces[face++];
    const float y = Uniform(rng, 0, width);
    float u = Uniform(rng, 0, 1), v = Uniform(rng, 0, 1);
    if (face == 0) out.emplace_back(u * run, y, 0.f);             // bottom
    if (face == 1) out.emplace_back(0.f, y, v * rise);            // back
    if (face == 2) out.emplace_back(u * run, y, (1 - u) * rise);  // slope
    if (face >= 3) {                                              // the two triangles
      if (u + v > 1) u = 1 - u, v = 1 - v;
      out.emplace_back(u * run, face == 3 ? 0.f : width, v * rise);
    }
  }
  return out;
}

// Camera frame (x right, y down, z forward) of a camera looking at `target` from `distance`,
// `elevation` above the table plane, `azimuth` around the vertical.
Eigen::Isometry3f CameraFromWorld(const Point& target, float distance, float elevation,
                                  float azimuth) {
  const Point eye =
      target + distance * Point(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const Point forward = (target - eye).normalized();
  const Point right = forward.cross(Point::UnitZ()).normalized();
  const Point down = forward.cross(right);
  Eigen::Matrix3f rotation;
  rotation.row(0) = right;
  rotation.row(1) = down;
  rotation.row(2) = forward;
  Eigen::Isometry3f camera = Eigen::Isometry3f::Identity();
  camera.linear() = rotation;
  camera.translation() = -rotation * eye;
  return camera;
}

// The points a 640x480 Kinect (f = 525 px) sees: nearest sample per pixel, range noise added.
Points SingleView(const Points& surface, const Eigen::Isometry3f& camera, Rng& rng) {
  constexpr int kWidth = 640, kHeight = 480;
  constexpr float kFocal = 525.f;
  std::vector<float> depth(kWidth * kHeight, std::numeric_limits<float>::infinity());
  std::vector<Point> nearest(kWidth * kHeight);
  for (const Point& s : surface) {
    const Point p = camera * s;
    if (p.z() <= 0.1f) continue;
    const int u = static_cast<int>(std::lround(kFocal * p.x() / p.z() + kWidth / 2.f));
    const int v = static_cast<int>(std::lround(kFocal * p.y() / p.z() + kHeight / 2.f));
    if (u < 0 || v < 0 || u >= kWidth || v >= kHeight) continue;
    const int at = v * kWidth + u;
    if (p.z() < depth[at]) depth[at] = p.z(), nearest[at] = p;
  }
  std::normal_distribution<float> noise(0, 1);
  Points out;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    if (!std::isfinite(depth[i])) continue;
    const float z = depth[i];
    out.push_back(nearest[i] * (1 + 0.0015f * z * noise(rng)));  // sigma 1.5 mm * z^2 along ray
  }
  return out;
}

Points Finite(const Points& points) {
  Points out;
  for (const Point& p : points)
    if (p.allFinite()) out.push_back(p);
  return out;
}

// Centred, scaled to `largest_extent_m`, 1 m in front of the camera.
Points Rescaled(const Points& points, float largest_extent_m) {
  Point lo = points.front(), hi = points.front();
  for (const Point& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Point centre = (lo + hi) / 2;
  const float scale = largest_extent_m / std::max((hi - lo).maxCoeff(), 1e-6f);
  Points out;
  for (const Point& p : points) out.push_back((p - centre) * scale + Point(0, 0, 1.0f));
  return out;
}

bool Write(const std::string& path, const Points& points) {
  Cloud cloud;
  cloud.points = points;
  cloud.width = static_cast<std::uint32_t>(points.size());
  const auto status =
      affordance::core::WritePcdFile(path, cloud, affordance::core::PcdEncoding::kBinaryCompressed);
  if (!status.ok()) std::fprintf(stderr, "foreign_views: %s\n", status.ToString().c_str());
  return status.ok();
}

// The view of `surface` standing on a table (z = 0, 1 mm grid, 0.4 m square), cut to the box of
// `object` (the view without the table) grown by margin_m: what a detector's box takes.
Points CropOnTable(const Points& surface, const Points& object, const Eigen::Isometry3f& camera,
                   float margin_m, Rng& rng) {
  Points scene = surface;
  for (float x = -0.2f; x <= 0.2f; x += 0.001f)
    for (float y = -0.2f; y <= 0.2f; y += 0.001f) scene.emplace_back(x, y, 0.f);
  Point lo = object.front(), hi = object.front();
  for (const Point& p : object) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo.array() -= margin_m;
  hi.array() += margin_m;
  Points crop;
  for (const Point& p : SingleView(scene, camera, rng))
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) crop.push_back(p);
  return crop;
}

struct Split {
  std::ofstream manifest;
  int rows = 0;
  void Add(const std::string& file) {
    manifest << file << ",unknown\n";
    ++rows;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: foreign_views OUT_DIR FIXTURES_DIR [--views N] [--seed S]\n");
    return 2;
  }
  const std::filesystem::path out_dir = argv[1], fixtures = std::filesystem::absolute(argv[2]);
  int views = 12;
  unsigned seed = 1;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--views") views = std::atoi(argv[i + 1]);
    if (flag == "--seed") seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
  }
  std::filesystem::create_directories(out_dir / "clouds");
  Split tune, holdout, tune_crops, holdout_crops, third;
  tune.manifest.open(out_dir / "tune.csv");
  holdout.manifest.open(out_dir / "holdout.csv");
  tune_crops.manifest.open(out_dir / "crops_tune.csv");
  holdout_crops.manifest.open(out_dir / "crops_holdout.csv");
  third.manifest.open(out_dir / "third.csv");
  for (Split* split : {&tune, &holdout, &tune_crops, &holdout_crops, &third})
    split->manifest << "file,label\n";

  struct Shape {
    const char* name;
    ShapeSampler sample;
    Split* split;
    Split* crops;
  };
  const Shape shapes[] = {{"sphere", Sphere, &tune, &tune_crops},
                          {"cone", Cone, &tune, &tune_crops},
                          {"pyramid", Pyramid, &tune, &tune_crops},
                          {"torus", Torus, &holdout, &holdout_crops},
                          {"bracket", Bracket, &holdout, &holdout_crops},
                          {"ellipsoid", Ellipsoid, &holdout, &holdout_crops}};
  Rng rng(seed), crop_rng(seed + 1000);
  for (const Shape& shape : shapes) {
    for (int v = 0; v < views; ++v) {
      Points surface = shape.sample(rng, 400000);
      // A random turn about the vertical and, for a third of the views, a tilt (lying down).
      Eigen::Matrix3f turn =
          Eigen::AngleAxisf(Uniform(rng, 0, 2 * kPi), Eigen::Vector3f::UnitZ()).toRotationMatrix();
      if (v % 3 == 2) turn = turn * Eigen::AngleAxisf(kPi / 2, Eigen::Vector3f::UnitX());
      Point lowest(0, 0, std::numeric_limits<float>::infinity());
      for (Point& p : surface) p = turn * p, lowest.z() = std::min(lowest.z(), p.z());
      for (Point& p : surface) p.z() -= lowest.z();
      const auto camera = CameraFromWorld(Point(0, 0, 0.05f), Uniform(rng, 0.8f, 1.3f),
                                          Uniform(rng, 0.52f, 0.96f), Uniform(rng, 0, 2 * kPi));
      const std::string file = "clouds/" + std::string(shape.name) + std::to_string(v) + ".pcd";
      const Points view = SingleView(surface, camera, rng);
      if (!Write((out_dir / file).string(), view)) return 1;
      shape.split->Add(file);
      const std::string crop =
          "clouds/" + std::string(shape.name) + std::to_string(v) + "_crop.pcd";
      if (!Write((out_dir / crop).string(), CropOnTable(surface, view, camera, 0.03f, crop_rng)))
        return 1;
      shape.crops->Add(crop);
    }
  }

  // The third family after the others, from its own random stream: the two sets stay as they
  // were. Single views only (no crops).
  struct ThirdShape {
    const char* name;
    ShapeSampler sample;
  };
  const ThirdShape third_shapes[] = {
      {"superquadric", Superquadric}, {"capsule", Capsule}, {"wedge", Wedge}};
  Rng third_rng(seed + 2000);
  for (const ThirdShape& shape : third_shapes) {
    for (int v = 0; v < views; ++v) {
      Points surface = shape.sample(third_rng, 400000);
      Eigen::Matrix3f turn =
          Eigen::AngleAxisf(Uniform(third_rng, 0, 2 * kPi), Eigen::Vector3f::UnitZ())
              .toRotationMatrix();
      if (v % 3 == 2) turn = turn * Eigen::AngleAxisf(kPi / 2, Eigen::Vector3f::UnitX());
      float lowest = std::numeric_limits<float>::infinity();
      for (Point& p : surface) p = turn * p, lowest = std::min(lowest, p.z());
      for (Point& p : surface) p.z() -= lowest;
      const auto camera =
          CameraFromWorld(Point(0, 0, 0.05f), Uniform(third_rng, 0.8f, 1.3f),
                          Uniform(third_rng, 0.52f, 0.96f), Uniform(third_rng, 0, 2 * kPi));
      const std::string file = "clouds/" + std::string(shape.name) + std::to_string(v) + ".pcd";
      if (!Write((out_dir / file).string(), SingleView(surface, camera, third_rng))) return 1;
      third.Add(file);
    }
  }

  struct Fixture {
    const char* file;
    Split* split;
  };
  const Fixture fixture_files[] = {
      {"car6.pcd", &tune},           {"person.pcd", &tune},
      {"office1.pcd", &tune},        {"bunny.pcd", &holdout},
      {"five_people.pcd", &holdout}, {"table_scene_mug_stereo_textured.pcd", &holdout},
      {"room_scan1.pcd", &holdout},  {"object_template_0.pcd", &holdout}};
  for (const Fixture& f : fixture_files) {
    auto cloud = affordance::core::ReadCloudFile((fixtures / f.file).string());
    if (!cloud.ok()) {
      std::fprintf(stderr, "foreign_views: skipping %s: %s\n", f.file,
                   cloud.status().ToString().c_str());
      continue;
    }
    const Points points = Finite(cloud->points);
    const std::string stem = std::filesystem::path(f.file).stem().string();
    for (float extent : {0.12f, 0.20f, 0.30f}) {
      const std::string file =
          "clouds/" + stem + "_" + std::to_string(static_cast<int>(extent * 100)) + "cm.pcd";
      if (!Write((out_dir / file).string(), Rescaled(points, extent))) return 1;
      f.split->Add(file);
    }
    if (cloud->organized()) f.split->Add((fixtures / f.file).string());
  }
  std::printf("foreign_views: %d tuning, %d held-out, %d third-family clouds in %s\n", tune.rows,
              holdout.rows, third.rows, out_dir.c_str());
  return 0;
}
