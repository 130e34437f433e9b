// DrawScenePicture: the format follows the extension (PNG read back by cairo, SVG and PDF by
// their headers), unknown extensions are refused before a file appears, and the PNG's pixels show
// each object in its colour in both views, the support plane tinted and the views side by side.
#include "drawing/scene_picture.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "drawing/canvas.h"

namespace affordance::drawing {
namespace {

namespace fs = std::filesystem;

// Two 10 cm squares standing on a 1 m x 1 m floor plane y = 0.3 (normal -y, so up is -y).
core::Cloud TwoObjectsOnAPlane(core::SceneSegmentation* segmentation) {
  core::Cloud cloud;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j)
      cloud.points.emplace_back(-0.5f + 0.01f * i, 0.3f, 0.6f + 0.01f * j);
  }
  segmentation->objects.resize(2);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 30; ++i) {
      for (int j = 0; j < 30; ++j) {
        segmentation->objects[k].indices.push_back(static_cast<std::uint32_t>(cloud.points.size()));
        cloud.points.emplace_back(-0.25f + 0.35f * k + 0.0033f * i, 0.29f - 0.0033f * j,
                                  1.0f + 0.001f * j);
      }
    }
  }
  cloud.points.emplace_back(NAN, NAN, NAN);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  segmentation->has_support = true;
  segmentation->support.normal = {0, -1, 0};
  segmentation->support.offset = 0.3f;  // n.p + d = 0 at y = 0.3
  return cloud;
}

std::string Head(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(n, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(n));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

class ScenePictureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("scene_picture_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    cloud_ = TwoObjectsOnAPlane(&segmentation_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  core::SceneSegmentation segmentation_;
  core::Cloud cloud_;
};

TEST_F(ScenePictureTest, PngShowsEveryObjectInItsColourInBothViewsAndTheSupportPlane) {
  ScenePictureOptions options;
  ASSERT_TRUE(DrawScenePicture(cloud_, segmentation_, {"#0 box 0.97", "#1 cup 0.55"},
                               File("scene.png"), options)
                  .ok());
  EXPECT_EQ(Head(File("scene.png"), 8), "\x89PNG\r\n\x1a\n");
  cairo_surface_t* png = cairo_image_surface_create_from_png(File("scene.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  const int width = cairo_image_surface_get_width(png),
            height = cairo_image_surface_get_height(png);
  EXPECT_EQ(height, options.panel_height);
  EXPECT_EQ(width, 2 * options.panel_width + kScenePanelGap);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  // Pixels of each object's colour (and of the support tint) per view, and their mean column.
  std::map<int, std::array<long, 2>> count;
  std::map<int, std::array<double, 2>> column_sum;
  long tinted_top = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const auto pixel = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
      const std::array<std::uint8_t, 3> c = {static_cast<std::uint8_t>(pixel >> 16),
                                             static_cast<std::uint8_t>(pixel >> 8),
                                             static_cast<std::uint8_t>(pixel)};
      const int view = x < options.panel_width ? 0 : 1;
      for (int k = 0; k < 2; ++k) {
        if (c == ObjectColour(static_cast<std::size_t>(k))) {
          ++count[k][view];
          column_sum[k][view] += x;
        }
      }
      if (view == 0 && c == std::array<std::uint8_t, 3>{64, 96, 140}) ++tinted_top;
    }
  }
  cairo_surface_destroy(png);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(count[k][0], 100) << "object " << k << " in the top view";
    EXPECT_GT(count[k][1], 400) << "object " << k << " in the front view";
  }
  // Object 1 is 35 cm to the right of object 0 in both views.
  for (int view = 0; view < 2; ++view) {
    EXPECT_GT(column_sum[1][view] / count[1][view], column_sum[0][view] / count[0][view] + 50);
  }
  EXPECT_GT(tinted_top, 5000) << "support plane points tinted in the top view";
}

TEST_F(ScenePictureTest, SvgAndPdfByExtensionAndUnknownExtensionsRefused) {
  ASSERT_TRUE(DrawScenePicture(cloud_, segmentation_, {"a", "b"}, File("scene.svg")).ok());
  const std::string svg = Head(File("scene.svg"), 400);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << svg;
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  ASSERT_TRUE(DrawScenePicture(cloud_, segmentation_, {"a", "b"}, File("scene.PDF")).ok());
  EXPECT_EQ(Head(File("scene.PDF"), 5), "%PDF-");
  for (const std::string name : {"scene.jpg", "scene", "scene.png.bak"}) {
    const core::Status refused = DrawScenePicture(cloud_, segmentation_, {}, File(name));
    EXPECT_EQ(refused.code(), core::StatusCode::kInvalidArgument) << name;
    EXPECT_NE(refused.message().find(".png, .svg or .pdf"), std::string::npos);
    EXPECT_FALSE(fs::exists(File(name))) << name;
  }
  EXPECT_EQ(FormatForPath("a/b.Svg").value(), FileFormat::kSvg);
}

TEST_F(ScenePictureTest, BadOptionsEmptyCloudsAndUnwritablePathsAreErrors) {
  ScenePictureOptions bad;
  bad.panel_width = 0;
  EXPECT_EQ(DrawScenePicture(cloud_, segmentation_, {}, File("x.png"), bad).code(),
            core::StatusCode::kInvalidArgument);
  core::Cloud empty;
  empty.points.emplace_back(NAN, 0, 0);
  empty.width = 1;
  EXPECT_EQ(DrawScenePicture(empty, {}, {}, File("x.png")).code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(DrawScenePicture(cloud_, segmentation_, {}, File("absent/dir/x.png")).code(),
            core::StatusCode::kNotFound);
  EXPECT_FALSE(fs::exists(File("x.png")));
}

}  // namespace
}  // namespace affordance::drawing
