#include "drawing/scene_picture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "drawing/canvas.h"
#include "drawing/label_layout.h"

namespace affordance::drawing {
namespace {

using Rgb = std::array<std::uint8_t, 3>;
constexpr Rgb kBackground = {24, 26, 32};
constexpr Rgb kSupportTint = {64, 96, 140};
constexpr double kTitleBand = 30;  // pixels above each view for its title
constexpr double kFontSize = 14;

struct ViewFrame {
  Eigen::Vector3f right, up, forward;
};

ViewFrame MakeFrame(const Eigen::Vector3f& up_hint) {
  ViewFrame f;
  f.up = up_hint.norm() > 0 ? up_hint.normalized() : Eigen::Vector3f(0, -1, 0);
  Eigen::Vector3f forward = Eigen::Vector3f::UnitZ() - f.up.z() * f.up;
  if (forward.norm() < 1e-3f) forward = Eigen::Vector3f::UnitY() - f.up.y() * f.up;
  f.forward = forward.normalized();
  f.right = f.forward.cross(f.up).normalized();
  return f;
}

core::Status CheckOptions(const ScenePictureOptions& o) {
  if (o.panel_width < 64 || o.panel_height < 64 || o.panel_width > 4096 || o.panel_height > 4096) {
    return core::InvalidArgument("panel size must be within 64..4096");
  }
  if (!(o.margin_m >= 0) || !(o.max_depth_m > 0) || o.point_size < 1 || o.point_size > 16 ||
      !o.up.allFinite() || !(o.support_band_m >= 0)) {
    return core::InvalidArgument("bad scene picture options");
  }
  return core::Status::Ok();
}

// One view's points, z-buffered into a cairo image surface (painted into any canvas).
class PointLayer {
 public:
  PointLayer(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                 cairo_surface_destroy),
        depth_(static_cast<std::size_t>(width) * height, std::numeric_limits<float>::infinity()),
        width_(width),
        height_(height) {
    cairo_surface_flush(surface_.get());
    data_ = cairo_image_surface_get_data(surface_.get());
    stride_ = cairo_image_surface_get_stride(surface_.get());
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) Set(x, y, kBackground);
    }
  }
  void Splat(int x, int y, int size, float depth, const Rgb& c) {
    for (int py = y; py < y + size; ++py) {
      for (int px = x; px < x + size; ++px) {
        if (px < 0 || py < 0 || px >= width_ || py >= height_) continue;
        float& d = depth_[static_cast<std::size_t>(py) * width_ + px];
        if (depth >= d) continue;
        d = depth;
        Set(px, py, c);
      }
    }
  }
  cairo_surface_t* surface() {
    cairo_surface_mark_dirty(surface_.get());
    return surface_.get();
  }

 private:
  void Set(int x, int y, const Rgb& c) {
    auto* pixel =
        reinterpret_cast<std::uint32_t*>(data_ + static_cast<std::ptrdiff_t>(y) * stride_) + x;
    *pixel = (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | c[2];
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::vector<float> depth_;
  unsigned char* data_ = nullptr;
  int stride_ = 0, width_, height_;
};

void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1) {
  cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}

void Text(cairo_t* cr, double x, double baseline, const std::string& text) {
  cairo_move_to(cr, x, baseline);
  cairo_show_text(cr, text.c_str());
}

// Light text on a dark box whose right edge is at `right`.
void TextRightAligned(cairo_t* cr, double right, double baseline, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  const double x = right - extents.x_advance - 6;
  cairo_set_source_rgba(cr, 0, 0, 0, 0.7);
  cairo_rectangle(cr, x - 4, baseline - kFontSize, extents.x_advance + 8, kFontSize + 6);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.75, 0.82, 0.95);
  Text(cr, x, baseline, text);
}

// A bar of a round length in the lower left corner of a view, `scale` metres per pixel.
void DrawScaleBar(cairo_t* cr, double left, double bottom, double panel_width, double scale) {
  const double metres = NiceScaleLength(0.3 * panel_width * scale);
  if (metres <= 0) return;
  const double length = metres / scale, x = left + 14, y = bottom - 16;
  cairo_set_source_rgb(cr, 0.95, 0.95, 0.95);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, x, y - 5);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + length, y);
  cairo_line_to(cr, x + length, y - 5);
  cairo_stroke(cr);
  char label[32];
  if (metres >= 1) {
    std::snprintf(label, sizeof label, "%g m", metres);
  } else {
    std::snprintf(label, sizeof label, "%g cm", metres * 100);
  }
  Text(cr, x + length + 6, y + 4, label);
}

struct View {
  std::string title;
  double left = 0;  // canvas x of the view's left edge
  PointLayer layer;
  std::vector<double> anchor_x_sum, anchor_top;  // per object
  std::vector<long> anchor_count;
};

}  // namespace

std::array<std::uint8_t, 3> ObjectColour(std::size_t k) {
  static constexpr Rgb kPalette[] = {{230, 25, 75},   {60, 180, 75},  {255, 225, 25},
                                     {0, 130, 200},   {245, 130, 48}, {145, 30, 180},
                                     {70, 240, 240},  {240, 50, 230}, {210, 245, 60},
                                     {250, 190, 212}, {0, 128, 128},  {170, 110, 40}};
  return kPalette[k % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

core::Status DrawScenePicture(const core::Cloud& cloud, const core::SceneSegmentation& segmentation,
                              const std::vector<std::string>& captions, const std::string& path,
                              ScenePictureOptions o) {
  AFF_RETURN_IF_ERROR(CheckOptions(o));
  AFF_RETURN_IF_ERROR(FormatForPath(path).status());
  const bool has_support = segmentation.has_support && segmentation.support.normal.norm() > 0;
  if (has_support && o.up.norm() == 0) o.up = segmentation.support.normal;
  const ViewFrame frame = MakeFrame(o.up);
  const auto& objects = segmentation.objects;
  const std::size_t n = cloud.points.size();
  std::vector<int> owner(n, -1);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    for (std::uint32_t i : objects[k].indices) {
      if (i < n) owner[i] = static_cast<int>(k);
    }
  }
  auto drawable = [&](std::size_t i) {
    return cloud.points[i].allFinite() && cloud.points[i].z() <= o.max_depth_m;
  };
  bool any_object = false;
  for (std::size_t i = 0; i < n && !any_object; ++i) any_object = owner[i] >= 0 && drawable(i);
  // Extent in view coordinates (right, up, forward) of the objects, or of everything.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!drawable(i) || (any_object && owner[i] < 0)) continue;
    const core::Point& p = cloud.points[i];
    const Eigen::Vector3f v(frame.right.dot(p), frame.up.dot(p), frame.forward.dot(p));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (!(lo.array() <= hi.array()).all()) return core::InvalidArgument("nothing to draw");
  // The support plane (up = its normal, so up-coordinate = -offset) stays in the front view.
  const float plane_up = has_support ? -segmentation.support.offset : 0.0f;
  if (has_support) lo.y() = std::min(lo.y(), plane_up);
  lo.array() -= o.margin_m;
  hi.array() += o.margin_m;
  const double pw = o.panel_width, ph = o.panel_height, usable = ph - kTitleBand;
  const double scale = std::max({(hi.x() - lo.x()) / pw, (hi.z() - lo.z()) / usable,
                                 (hi.y() - lo.y()) / usable});  // metres per pixel
  const Eigen::Vector3f mid = 0.5f * (lo + hi);
  auto column = [&](float across) { return (across - mid.x()) / scale + 0.5 * pw; };
  auto row = [&](float upwards, float centre) {
    return kTitleBand + 0.5 * usable - (upwards - centre) / scale;
  };

  const double gap = kScenePanelGap;
  View views[2] = {{"Top view (from above, far side up)",
                    0,
                    PointLayer(o.panel_width, o.panel_height),
                    {},
                    {},
                    {}},
                   {"Front view (from the sensor)",
                    pw + gap,
                    PointLayer(o.panel_width, o.panel_height),
                    {},
                    {},
                    {}}};
  for (View& v : views) {
    v.anchor_x_sum.assign(objects.size(), 0);
    v.anchor_top.assign(objects.size(), INFINITY);
    v.anchor_count.assign(objects.size(), 0);
  }
  const float height_range = std::max(hi.y() - lo.y(), 1e-3f);
  const float depth_range = std::max(hi.z() - lo.z(), 1e-3f);
  for (std::size_t i = 0; i < n; ++i) {
    if (!drawable(i)) continue;
    const core::Point& p = cloud.points[i];
    const float r = frame.right.dot(p), u = frame.up.dot(p), f = frame.forward.dot(p);
    const double x = column(r);
    const double y[2] = {row(f, mid.z()), row(u, mid.y())};
    const float depth[2] = {-u, f};
    Rgb colour[2];
    if (owner[i] >= 0) {
      const auto k = static_cast<std::size_t>(owner[i]);
      colour[0] = colour[1] = ObjectColour(k);
      for (int v = 0; v < 2; ++v) {
        views[v].anchor_x_sum[k] += x;
        views[v].anchor_top[k] = std::min(views[v].anchor_top[k], y[v]);
        ++views[v].anchor_count[k];
      }
    } else {
      const auto g_top =
          static_cast<std::uint8_t>(70 + 110 * std::clamp((u - lo.y()) / height_range, 0.0f, 1.0f));
      const auto g_front =
          static_cast<std::uint8_t>(70 + 110 * std::clamp((hi.z() - f) / depth_range, 0.0f, 1.0f));
      colour[0] = {g_top, g_top, g_top};
      colour[1] = {g_front, g_front, g_front};
      if (has_support && std::abs(u - plane_up) <= o.support_band_m) colour[0] = kSupportTint;
    }
    for (int v = 0; v < 2; ++v) {
      views[v].layer.Splat(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y[v])),
                           o.point_size, depth[v], colour[v]);
    }
  }

  AFF_ASSIGN_OR_RETURN(const std::unique_ptr<Canvas> canvas,
                       Canvas::Create(path, static_cast<int>(2 * pw + gap), o.panel_height));
  cairo_t* cr = canvas->cr();
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, kFontSize);
  for (int v = 0; v < 2; ++v) {
    View& view = views[v];
    cairo_save(cr);
    cairo_rectangle(cr, view.left, 0, pw, ph);
    cairo_clip(cr);
    cairo_set_source_surface(cr, view.layer.surface(), view.left, 0);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.92, 0.92, 0.92);
    Text(cr, view.left + 10, 20, view.title);
    if (has_support && v == 1) {  // the plane seen edge-on
      const double y = row(plane_up, mid.y());
      SetColour(cr, kSupportTint);
      cairo_set_line_width(cr, 2);
      const double dashes[] = {8, 5};
      cairo_set_dash(cr, dashes, 2, 0);
      cairo_move_to(cr, view.left, y);
      cairo_line_to(cr, view.left + pw, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      TextRightAligned(cr, view.left + pw, y + 20, "support plane (edge-on)");
    } else if (has_support) {
      TextRightAligned(cr, view.left + pw, ph - 12, "blue: support plane");
    }
    DrawScaleBar(cr, view.left, ph, pw, scale);

    // Captions beside their objects, never on top of one another.
    std::vector<LabelRequest> requests;
    std::vector<std::size_t> shown;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (view.anchor_count[k] == 0) continue;
      const std::string text =
          k < captions.size() && !captions[k].empty() ? captions[k] : "#" + std::to_string(k);
      cairo_text_extents_t extents;
      cairo_text_extents(cr, text.c_str(), &extents);
      requests.push_back({view.left + view.anchor_x_sum[k] / view.anchor_count[k],
                          view.anchor_top[k], extents.x_advance + 10, kFontSize + 8});
      shown.push_back(k);
    }
    const std::vector<Box> boxes =
        PlaceLabels(requests, {view.left + 2, kTitleBand, pw - 4, ph - kTitleBand - 34});
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      const std::size_t k = shown[j];
      const Box& b = boxes[j];
      const Rgb c = ObjectColour(k);
      SetColour(cr, c);
      cairo_set_line_width(cr, 1.5);
      const double bx = std::clamp(requests[j].anchor_x, b.x, b.x + b.width);
      const double by = requests[j].anchor_y < b.y ? b.y : b.y + b.height;
      cairo_move_to(cr, bx, by);
      cairo_line_to(cr, requests[j].anchor_x, requests[j].anchor_y);
      cairo_stroke(cr);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.78);
      cairo_rectangle(cr, b.x, b.y, b.width, b.height);
      cairo_fill_preserve(cr);
      SetColour(cr, c);
      cairo_stroke(cr);
      const std::string text =
          k < captions.size() && !captions[k].empty() ? captions[k] : "#" + std::to_string(k);
      Text(cr, b.x + 5, b.y + b.height - 6, text);
    }
    cairo_restore(cr);
  }
  return canvas->Finish();
}

}  // namespace affordance::drawing
