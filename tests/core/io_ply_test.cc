// ReadPly on PLY files encoded here, in all three formats, from a known cloud: float and double
// coordinates, optional uchar colour, extra properties and face elements (list properties) both
// before and after the vertices, which the reader must skip byte-exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "core/io/cloud_reader.h"

namespace affordance::core {
namespace {

enum class Format { kAscii, kLittle, kBig };

struct Vertex {
  double x, y, z;
  std::uint8_t r, g, b;
  std::uint16_t intensity;
};

class PlyEncoder {
 public:
  explicit PlyEncoder(Format format) : format_(format) {}

  template <typename T>
  void Put(T v) {
    if (format_ == Format::kAscii) {
      if (!line_.empty()) line_ += ' ';
      if constexpr (std::is_floating_point_v<T>) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
        line_ += buf;
      } else {
        line_ += std::to_string(static_cast<long long>(v));
      }
      return;
    }
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if (format_ == Format::kBig) std::reverse(bytes, bytes + sizeof(T));
    body_.append(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
  void EndInstance() {
    if (format_ == Format::kAscii) body_ += line_ + "\n", line_.clear();
  }
  const std::string& body() const { return body_; }

 private:
  Format format_;
  std::string line_, body_;
};

const char* FormatName(Format f) {
  return f == Format::kAscii    ? "ascii"
         : f == Format::kLittle ? "binary_little_endian"
                                : "binary_big_endian";
}

std::vector<Vertex> Vertices() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-2, 2);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<Vertex> v(37);
  for (auto& p : v) {
    p = {coord(rng),
         coord(rng),
         coord(rng),
         static_cast<std::uint8_t>(byte(rng)),
         static_cast<std::uint8_t>(byte(rng)),
         static_cast<std::uint8_t>(byte(rng)),
         static_cast<std::uint16_t>(byte(rng) * 200)};
  }
  return v;
}

void PutFaces(PlyEncoder* enc, int faces, int vertices) {
  for (int f = 0; f < faces; ++f) {
    const std::uint8_t n = static_cast<std::uint8_t>(f % 5);  // 0..4 indices, incl. empty lists
    enc->Put(n);
    for (int k = 0; k < n; ++k) enc->Put<std::int32_t>((f + k) % vertices);
    enc->Put<float>(0.5f * f);  // a scalar after the list
    enc->EndInstance();
  }
}

// x y z as double or float, then ushort intensity, then optionally red green blue.
std::string EncodePly(const std::vector<Vertex>& vs, Format format, bool doubles, bool color) {
  const int faces = 11;
  std::string header = std::string("ply\nformat ") + FormatName(format) +
                       " 1.0\ncomment made by io_ply_test\nobj_info synthetic\n";
  const std::string face_element =
      "element face " + std::to_string(faces) +
      "\nproperty list uchar int vertex_indices\nproperty float quality\n";
  header += face_element;  // before the vertices
  const char* t = doubles ? "double" : "float";
  header += "element vertex " + std::to_string(vs.size()) + "\nproperty " + t + " x\nproperty " +
            t + " y\nproperty " + t + " z\nproperty ushort intensity\n";
  if (color) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += face_element;  // and after them
  header += "end_header\n";
  PlyEncoder enc(format);
  PutFaces(&enc, faces, static_cast<int>(vs.size()));
  for (const Vertex& v : vs) {
    if (doubles) {
      enc.Put(v.x), enc.Put(v.y), enc.Put(v.z);
    } else {
      enc.Put(static_cast<float>(v.x)), enc.Put(static_cast<float>(v.y)),
          enc.Put(static_cast<float>(v.z));
    }
    enc.Put(v.intensity);
    if (color) enc.Put(v.r), enc.Put(v.g), enc.Put(v.b);
    enc.EndInstance();
  }
  PutFaces(&enc, faces, static_cast<int>(vs.size()));
  return header + enc.body();
}

using PlyParam = std::tuple<Format, bool, bool>;
class PlyRead : public ::testing::TestWithParam<PlyParam> {};

TEST_P(PlyRead, MatchesTheEncodedVertices) {
  const auto [format, doubles, color] = GetParam();
  const std::vector<Vertex> vs = Vertices();
  const std::string bytes = EncodePly(vs, format, doubles, color);
  StatusOr<Cloud> cloud = ReadCloud(bytes);  // sniffed as PLY
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->size(), vs.size());
  EXPECT_EQ(cloud->width, vs.size());
  EXPECT_EQ(cloud->height, 1u);
  ASSERT_EQ(cloud->rgb.size(), color ? vs.size() : 0u);
  for (std::size_t i = 0; i < vs.size(); ++i) {
    EXPECT_EQ(cloud->points[i], Point(static_cast<float>(vs[i].x), static_cast<float>(vs[i].y),
                                      static_cast<float>(vs[i].z)))
        << "vertex " << i;
    if (color) {
      const std::uint32_t rgb = (std::uint32_t{vs[i].r} << 16) | (vs[i].g << 8) | vs[i].b;
      EXPECT_EQ(cloud->rgb[i], rgb) << "vertex " << i;
    }
  }
  StatusOr<Cloud> direct = ReadPly(bytes);
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(direct->points, cloud->points);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, PlyRead,
                         ::testing::Combine(::testing::Values(Format::kAscii, Format::kLittle,
                                                              Format::kBig),
                                            ::testing::Bool(), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<PlyParam>& info) {
                           const PlyParam& p = info.param;
                           return std::string(FormatName(std::get<0>(p))) +
                                  (std::get<1>(p) ? "_double" : "_float") +
                                  (std::get<2>(p) ? "_rgb" : "");
                         });

TEST(PlyReadEdge, CrlfHeaderAndEmptyVertexElement) {
  const std::string bytes =
      "ply\r\nformat ascii 1.0\r\nelement vertex 0\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nend_header\r\n";
  StatusOr<Cloud> cloud = ReadCloud(bytes);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->size(), 0u);
}

}  // namespace
}  // namespace affordance::core
