// RenderScene / EncodePng: the PNG is checked chunk by chunk (signature, IHDR, CRC-32 of every
// chunk), inflated with zlib, and object pixels must carry their object's colour.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "core/io/cloud_reader.h"
#include "core/scene/png_encoder.h"
#include "core/scene/render.h"
#include "core/scene/scene.h"

namespace affordance::core {
namespace {

std::uint32_t U32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

struct Decoded {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

// A strict decoder for what EncodePng writes (8-bit RGB, filter 0): fails the test on any error.
Decoded DecodePng(const std::string& png) {
  Decoded d;
  EXPECT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  std::vector<std::string> types;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = U32(png, at);
    EXPECT_LE(at + 12 + length, png.size());
    const std::string type = png.substr(at + 4, 4);
    const std::string body = png.substr(at + 4, 4 + length);
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    EXPECT_EQ(crc, U32(png, at + 8 + length)) << "CRC of " << type;
    types.push_back(type);
    if (type == "IHDR") {
      EXPECT_EQ(length, 13u);
      d.width = U32(png, at + 8);
      d.height = U32(png, at + 12);
      EXPECT_EQ(png[at + 16], 8);  // bit depth
      EXPECT_EQ(png[at + 17], 2);  // RGB
    } else if (type == "IDAT") {
      idat += png.substr(at + 8, length);
    }
    at += 12 + length;
  }
  EXPECT_EQ(types.front(), "IHDR");
  EXPECT_EQ(types.back(), "IEND");
  std::vector<std::uint8_t> raw((std::size_t(d.width) * 3 + 1) * d.height);
  uLongf raw_size = static_cast<uLongf>(raw.size());
  EXPECT_EQ(uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()),
                       static_cast<uLong>(idat.size())),
            Z_OK);
  EXPECT_EQ(raw_size, raw.size());
  for (std::uint32_t y = 0; y < d.height; ++y) {
    const std::uint8_t* row = &raw[y * (std::size_t(d.width) * 3 + 1)];
    EXPECT_EQ(row[0], 0) << "filter type of row " << y;
    d.rgb.insert(d.rgb.end(), row + 1, row + 1 + std::size_t(d.width) * 3);
  }
  return d;
}

TEST(PngEncoder, RoundTripsPixelsExactly) {
  std::vector<std::uint8_t> rgb(7 * 5 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37);
  StatusOr<std::string> png = EncodePng(7, 5, rgb);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const Decoded d = DecodePng(*png);
  EXPECT_EQ(d.width, 7u);
  EXPECT_EQ(d.height, 5u);
  EXPECT_EQ(d.rgb, rgb);
}

TEST(PngEncoder, RejectsBadSizes) {
  EXPECT_FALSE(EncodePng(0, 5, {}).ok());
  EXPECT_FALSE(EncodePng(2, 2, std::vector<std::uint8_t>(11)).ok());
  EXPECT_FALSE(EncodePng(100000, 1, std::vector<std::uint8_t>(300000)).ok());
}

// Two flat squares of points 1 m in front of the sensor and a grey background plane behind.
Cloud TwoSquares(std::vector<SceneObject>* objects) {
  Cloud cloud;
  objects->assign(2, {});
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) {
        objects->at(k).indices.push_back(static_cast<std::uint32_t>(cloud.points.size()));
        cloud.points.emplace_back(-0.2f + 0.25f * k + 0.002f * i, -0.1f + 0.002f * j,
                                  1.0f + 0.001f * j);
      }
    }
  }
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j)
      cloud.points.emplace_back(-0.4f + 0.008f * i, -0.3f + 0.006f * j, 1.6f);
  }
  cloud.points.emplace_back(NAN, NAN, NAN);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  return cloud;
}

TEST(RenderScene, DrawsObjectsInTheirColoursSideBySide) {
  std::vector<SceneObject> objects;
  const Cloud cloud = TwoSquares(&objects);
  RenderOptions options;
  StatusOr<std::string> png = RenderScene(cloud, objects, {"box", "cup"}, options);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const Decoded d = DecodePng(*png);
  EXPECT_EQ(d.width, static_cast<std::uint32_t>(2 * options.panel_width + 4));
  EXPECT_EQ(d.height, static_cast<std::uint32_t>(options.panel_height));
  // Count pixels of each object colour in the left (top view) and right (front view) halves.
  std::map<int, std::array<long, 2>> count;
  for (std::size_t p = 0; p < std::size_t(d.width) * d.height; ++p) {
    const std::array<std::uint8_t, 3> c = {d.rgb[3 * p], d.rgb[3 * p + 1], d.rgb[3 * p + 2]};
    const int half = (p % d.width) < static_cast<std::size_t>(options.panel_width) ? 0 : 1;
    for (int k = 0; k < 2; ++k) {
      if (c == ObjectColour(static_cast<std::size_t>(k))) ++count[k][half];
    }
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(count[k][0], 100) << "object " << k << " in the top view";
    EXPECT_GT(count[k][1], 400) << "object " << k << " in the front view";
  }
  EXPECT_NE(ObjectColour(0), ObjectColour(1));
}

TEST(RenderScene, RejectsBadOptionsAndEmptyClouds) {
  std::vector<SceneObject> objects;
  const Cloud cloud = TwoSquares(&objects);
  RenderOptions bad;
  bad.panel_width = 0;
  EXPECT_EQ(RenderScene(cloud, objects, {}, bad).status().code(), StatusCode::kInvalidArgument);
  Cloud empty;
  empty.points.emplace_back(NAN, 0, 0);
  empty.width = 1;
  EXPECT_EQ(RenderScene(empty, std::vector<SceneObject>{}, {}).status().code(),
            StatusCode::kInvalidArgument);
}

// Renders a real mOSD frame to /tmp/scene.png for a person to look at.
TEST(RenderScene, RendersARealFrame) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/osd/learn/frames/learn36.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "mOSD frame absent: " << path;
  StatusOr<Cloud> cloud = ReadCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  StatusOr<SceneSegmentation> scene = SegmentScene(*cloud);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < scene->objects.size(); ++k) {
    labels.push_back("obj" + std::to_string(k) + " " +
                     std::to_string(scene->objects[k].indices.size()));
  }
  StatusOr<std::string> png = RenderScene(*cloud, *scene, labels);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const Decoded d = DecodePng(*png);
  EXPECT_GT(d.width, 0u);
  std::ofstream("/tmp/scene.png", std::ios::binary) << *png;
  std::printf("wrote /tmp/scene.png (%zu bytes, %u x %u)\n", png->size(), d.width, d.height);
}

}  // namespace
}  // namespace affordance::core
