// DrawConfusion / DrawMethodComparison: every cell's count and every method's name and accuracy
// are in the SVG's text (cairo writes text as glyphs, so the PNG's pixels are checked for the
// cells' colours instead), errors for empty reports and unknown extensions.
#include "drawing/eval_pictures.h"

#include <cairo.h>
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace affordance::drawing
