// primitive_meshes: writes simple box and cylinder models (OBJ, metres, +z up) and a manifest
// naming them, for teaching from meshes (scripts/evaluate generates them; nothing is committed).
//
// usage: primitive_meshes OUT_DIR SHAPE...
//   SHAPE = box:XxYxZ | cylinder:DIAMETERxHEIGHT | lying-cylinder:DIAMETERxLENGTH |
//   pot:DIAMETERxHEIGHT | bowl:DIAMETERxHEIGHT | upturned-bowl:DIAMETERxHEIGHT (metres; the
//   lying cylinder has its axis along x, resting on its side; pots and bowls are open at the top,
//   walls 5 and 4 mm thick, the upturned bowl rests on its rim); the label is "box" or
//   "cylinder" (the mOSD data calls its bowls and pots cylindric objects).
// Writes OUT_DIR/<label>_<i>.obj and OUT_DIR/meshes.csv (file,label).
#include "core/virtual_sensor/primitive_meshes.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "mesh/mesh_writer.h"

namespace {

constexpr float kPotWall = 0.005f, kBowlWall = 0.004f;

int Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s OUT_DIR box:XxYxZ|cylinder:DxH|lying-cylinder:DxL|pot:DxH|bowl:DxH|"
               "upturned-bowl:DxH ...\n",
               argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Usage(argv[0]);
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  std::ofstream manifest(out / "meshes.csv");
  manifest << "file,label\n";
  for (int i = 2; i < argc; ++i) {
    const std::string spec = argv[i];
    float a = 0, b = 0, c = 0;
    affordance::core::TriangleMesh mesh;
    std::string label;
    if (std::sscanf(spec.c_str(), "box:%fx%fx%f", &a, &b, &c) == 3 && a > 0 && b > 0 && c > 0) {
      mesh = affordance::core::MakeBox({a, b, c});
      label = "box";
    } else if (std::sscanf(spec.c_str(), "cylinder:%fx%f", &a, &b) == 2 && a > 0 && b > 0) {
      mesh = affordance::core::MakeCylinder(a, b);
      label = "cylinder";
    } else if (std::sscanf(spec.c_str(), "lying-cylinder:%fx%f", &a, &b) == 2 && a > 0 && b > 0) {
      mesh = affordance::core::MakeCylinder(a, b);
      for (Eigen::Vector3f& v : mesh.vertices) v = Eigen::Vector3f(v.z(), v.y(), -v.x());
      affordance::core::NormalizePlacement(&mesh, 1.f);
      label = "cylinder";
    } else if (std::sscanf(spec.c_str(), "pot:%fx%f", &a, &b) == 2 && a > 0.02f && b > 0.01f) {
      mesh = affordance::core::MakePot(a, b, kPotWall);
      label = "cylinder";
    } else if (std::sscanf(spec.c_str(), "bowl:%fx%f", &a, &b) == 2 && a > 0.02f && b > 0.01f) {
      mesh = affordance::core::MakeBowl(a, b, kBowlWall);
      label = "cylinder";
    } else if (std::sscanf(spec.c_str(), "upturned-bowl:%fx%f", &a, &b) == 2 && a > 0.02f &&
               b > 0.01f) {
      mesh = affordance::core::MakeBowl(a, b, kBowlWall);
      // Mirrored in z (so each triangle's winding is reversed to keep it outward-facing).
      for (Eigen::Vector3f& v : mesh.vertices) v.z() = b - v.z();
      for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
      label = "cylinder";
    } else {
      std::fprintf(stderr, "bad shape '%s'\n", spec.c_str());
      return Usage(argv[0]);
    }
    const std::string file = label + "_" + std::to_string(i - 1) + ".obj";
    const affordance::core::Status st = affordance::mesh::WriteMesh((out / file).string(), mesh);
    if (!st.ok()) {
      std::fprintf(stderr, "%s\n", st.ToString().c_str());
      return 1;
    }
    manifest << file << "," << label << "\n";
  }
  manifest.close();
  if (!manifest) {
    std::fprintf(stderr, "cannot write %s\n", (out / "meshes.csv").c_str());
    return 1;
  }
  return 0;
}
