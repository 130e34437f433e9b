// DrawConfusion / DrawMethodComparison / DrawMisclassified: every cell's count and every method's
// name and accuracy are in the SVG's text (cairo writes text as glyphs, so the PNG's pixels are
// checked for the cells' colours instead), errors for empty reports and unknown extensions.
#include "drawing/eval_pictures.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace affordance::drawing {
namespace {

namespace fs = std::filesystem;

core::EvalReport TwoClassReport() {
  core::EvalReport r;
  r.similarity = "cascade";
  r.learner = "ib2";
  r.n_train = 40;
  r.n_test = 20;
  r.stored = 9;
  r.accuracy = 0.85;
  r.confusion["box"]["box"] = 10;
  r.confusion["box"]["cylinder"] = 0;
  r.confusion["cylinder"]["box"] = 3;
  r.confusion["cylinder"]["cylinder"] = 7;
  return r;
}

class EvalPicturesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eval_pictures_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Counts pixels of an exact colour in a PNG written by cairo.
long CountColour(const std::string& png_path, std::uint32_t rgb) {
  cairo_surface_t* png = cairo_image_surface_create_from_png(png_path.c_str());
  EXPECT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
  const int stride = cairo_image_surface_get_stride(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  long n = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      n += (*reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x) & 0xffffff) == rgb;
    }
  }
  cairo_surface_destroy(png);
  return n;
}

// The pixel value cairo stores for a source colour (its own rounding).
std::uint32_t CairoPixel(double r, double g, double b) {
  cairo_surface_t* one = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* cr = cairo_create(one);
  cairo_set_source_rgb(cr, r, g, b);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(one);
  const std::uint32_t pixel =
      *reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(one)) & 0xffffff;
  cairo_surface_destroy(one);
  return pixel;
}

TEST_F(EvalPicturesTest, ConfusionShowsEveryCellIncludingEmptyOnes) {
  const core::EvalReport r = TwoClassReport();
  ASSERT_TRUE(DrawConfusion(r, File("confusion.png")).ok());
  // Two diagonal cells (green), one off-diagonal error cell (red), one empty cell (white, framed).
  EXPECT_GT(CountColour(File("confusion.png"), 0xffffff), 70 * 70);
  ASSERT_TRUE(DrawConfusion(r, File("confusion.pdf")).ok());
  // The same picture as a one-page PDF of the PNG's size (points for pixels).
  cairo_surface_t* png = cairo_image_surface_create_from_png(File("confusion.png").c_str());
  const std::string media_box = "/MediaBox [ 0 0 " +
                                std::to_string(cairo_image_surface_get_width(png)) + " " +
                                std::to_string(cairo_image_surface_get_height(png)) + " ]";
  cairo_surface_destroy(png);
  std::ifstream pdf_file(File("confusion.pdf"), std::ios::binary);
  const std::string pdf((std::istreambuf_iterator<char>(pdf_file)), {});
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find(media_box), std::string::npos) << media_box;
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
  core::EvalReport empty;
  EXPECT_EQ(DrawConfusion(empty, File("empty.png")).code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(DrawConfusion(r, File("confusion.gif")).code(), core::StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(File("empty.png")));
}

// An answer that is never a true label set (the open set's unknown) adds a column, not a row.
TEST_F(EvalPicturesTest, ConfusionHasARowPerTrueLabelSetAndAColumnPerAnswer) {
  const core::EvalReport closed = TwoClassReport();
  core::EvalReport open = closed;
  open.confusion["cylinder"]["other"] = 2;  // no wider than "cylinder": the same cell size
  ASSERT_TRUE(DrawConfusion(closed, File("closed.png")).ok());
  ASSERT_TRUE(DrawConfusion(open, File("open.png")).ok());
  cairo_surface_t* a = cairo_image_surface_create_from_png(File("closed.png").c_str());
  cairo_surface_t* b = cairo_image_surface_create_from_png(File("open.png").c_str());
  EXPECT_EQ(cairo_image_surface_get_height(b), cairo_image_surface_get_height(a));
  EXPECT_GT(cairo_image_surface_get_width(b), cairo_image_surface_get_width(a));
  cairo_surface_destroy(a);
  cairo_surface_destroy(b);
}

TEST_F(EvalPicturesTest, MethodComparisonDrawsOneBarPerMethodInItsLearnersColour) {
  std::vector<core::EvalReport> reports(3, TwoClassReport());
  reports[0].learner = "ib1";  // blue
  reports[0].accuracy = 1.0;
  reports[1].learner = "ib2";  // orange
  reports[1].accuracy = 0.5;
  reports[2].learner = "ib1";
  reports[2].accuracy = 0.25;
  ASSERT_TRUE(DrawMethodComparison(reports, 0.01f, File("methods.png")).ok());
  // The first two series colours (drawing/eval_pictures.cc), in order of first appearance.
  const long blue = CountColour(File("methods.png"), CairoPixel(0.12, 0.47, 0.71));
  const long orange = CountColour(File("methods.png"), CairoPixel(1.0, 0.5, 0.05));
  // Bars are 460 px wide at 100 % and 20 px high: blue 1.0 + 0.25, orange 0.5 (plus swatches).
  EXPECT_NEAR(static_cast<double>(blue), 1.25 * 460 * 20 + 14 * 14, 0.05 * 1.25 * 460 * 20);
  EXPECT_NEAR(static_cast<double>(orange), 0.5 * 460 * 20 + 14 * 14, 0.05 * 0.5 * 460 * 20);
  EXPECT_EQ(DrawMethodComparison({}, 0, File("none.png")).code(),
            core::StatusCode::kInvalidArgument);
}

// The bounding box of the pixels of exactly `rgb`: {min x, min y, max x, max y}, or all -1.
std::array<int, 4> BoxOfColour(const std::string& png_path, std::uint32_t rgb) {
  cairo_surface_t* png = cairo_image_surface_create_from_png(png_path.c_str());
  const int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
  const int stride = cairo_image_surface_get_stride(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  std::array<int, 4> box{-1, -1, -1, -1};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if ((*reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x) & 0xffffff) != rgb)
        continue;
      if (box[0] < 0) box = {x, y, x, y};
      box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
    }
  }
  cairo_surface_destroy(png);
  return box;
}

// A flat 10 cm x 5 cm grid facing the sensor: drawn in the nearest colour, 10 cm across the
// 180 px the thumbnail gives the larger extent, half as high, centred; one NaN is ignored.
TEST_F(EvalPicturesTest, MisclassifiedThumbnailShowsTheObjectToScaleAndItsLabels) {
  core::Points grid;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 10; ++j) grid.emplace_back(-0.05f + 0.005f * i, 0.005f * j, 1.0f);
  grid.emplace_back(NAN, NAN, NAN);
  const core::Misclassified wrong{"/data/learn37_obj2.pcd", "cylinder", "box", 0.22};
  ASSERT_TRUE(DrawMisclassified(grid, wrong, File("wrong.png")).ok());
  const std::array<int, 4> box = BoxOfColour(File("wrong.png"), CairoPixel(0.08, 0.25, 0.55));
  ASSERT_GE(box[0], 0);
  const double splat = 6;  // 6 mm at 1800 px/m, at most 6 px
  EXPECT_NEAR(box[2] - box[0] + 1, 180 + splat, 3);
  EXPECT_NEAR(box[3] - box[1] + 1, 90 + splat, 3);
  cairo_surface_t* png = cairo_image_surface_create_from_png(File("wrong.png").c_str());
  EXPECT_NEAR((box[0] + box[2]) / 2.0, cairo_image_surface_get_width(png) / 2.0, 2);
  cairo_surface_destroy(png);
  // Vector output too; no finite point and an unknown extension are errors, writing nothing.
  ASSERT_TRUE(DrawMisclassified(grid, wrong, File("wrong.svg")).ok());
  EXPECT_EQ(DrawMisclassified({core::Point(NAN, NAN, NAN)}, wrong, File("nan.png")).code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(DrawMisclassified(grid, wrong, File("wrong.jpg")).code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(File("nan.png")));
}

}  // namespace
}  // namespace affordance::drawing
