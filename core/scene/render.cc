#include "core/scene/render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/scene/bitmap_font.h"
#include "core/scene/png_encoder.h"

namespace affordance::core {
namespace {

constexpr std::array<std::uint8_t, 3> kCanvas = {20, 22, 28};
constexpr std::array<std::uint8_t, 3> kTextBox = {0, 0, 0};

// One view: pixels, a depth buffer (smaller = nearer) and the mapping from metres.
class Panel {
 public:
  Panel(int width, int height) : w_(width), h_(height), rgb_(std::size_t(width) * height * 3) {
    for (std::size_t i = 0; i < rgb_.size(); i += 3)
      std::copy(kCanvas.begin(), kCanvas.end(), &rgb_[i]);
    depth_.assign(std::size_t(width) * height, std::numeric_limits<float>::infinity());
  }
  int width() const { return w_; }
  int height() const { return h_; }
  void Splat(int x, int y, int size, float depth, const std::array<std::uint8_t, 3>& c) {
    for (int dy = 0; dy < size; ++dy) {
      for (int dx = 0; dx < size; ++dx) {
        const int px = x + dx, py = y + dy;
        if (px < 0 || py < 0 || px >= w_ || py >= h_) continue;
        const std::size_t i = std::size_t(py) * w_ + px;
        if (depth >= depth_[i]) continue;
        depth_[i] = depth;
        std::copy(c.begin(), c.end(), &rgb_[3 * i]);
      }
    }
  }
  void Fill(int x0, int y0, int x1, int y1, const std::array<std::uint8_t, 3>& c) {
    for (int y = std::max(y0, 0); y < std::min(y1, h_); ++y) {
      for (int x = std::max(x0, 0); x < std::min(x1, w_); ++x) {
        std::copy(c.begin(), c.end(), &rgb_[3 * (std::size_t(y) * w_ + x)]);
      }
    }
  }
  // Text on a dark box whose top-left corner is (x, y).
  void Text(int x, int y, const std::string& text, int scale,
            const std::array<std::uint8_t, 3>& c) {
    Fill(x - scale, y - scale, x + TextWidth(text, scale) + scale, y + (kGlyphHeight + 1) * scale,
         kTextBox);
    for (std::size_t k = 0; k < text.size(); ++k) {
      const int gx = x + static_cast<int>(k) * kGlyphAdvance * scale;
      for (int r = 0; r < kGlyphHeight; ++r) {
        const std::uint8_t bits = GlyphRow(text[k], r);
        for (int col = 0; col < kGlyphWidth; ++col) {
          if ((bits >> (kGlyphWidth - 1 - col)) & 1) {
            Fill(gx + col * scale, y + r * scale, gx + (col + 1) * scale, y + (r + 1) * scale, c);
          }
        }
      }
    }
  }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  int w_, h_;
  std::vector<std::uint8_t> rgb_;
  std::vector<float> depth_;
};

struct ViewFrame {
  Eigen::Vector3f right, up, forward;
};

ViewFrame MakeFrame(const Eigen::Vector3f& up_hint) {
  ViewFrame f;
  f.up = up_hint.norm() > 0 ? up_hint.normalized() : Eigen::Vector3f(0, -1, 0);
  Eigen::Vector3f fwd = Eigen::Vector3f::UnitZ() - f.up.z() * f.up;
  if (fwd.norm() < 1e-3f)
    fwd = Eigen::Vector3f::UnitY() - f.up.y() * f.up;  // looking straight down
  f.forward = fwd.normalized();
  f.right = f.forward.cross(f.up).normalized();
  return f;
}

Status CheckOptions(const RenderOptions& o) {
  if (o.panel_width < 32 || o.panel_height < 32 || o.panel_width > 4096 || o.panel_height > 4096) {
    return InvalidArgument("panel size must be in 32..4096");
  }
  if (!(o.margin >= 0) || !(o.max_depth > 0) || o.point_size < 1 || o.point_size > 16 ||
      o.text_scale < 1 || o.text_scale > 8 || !o.up.allFinite()) {
    return InvalidArgument("bad render options");
  }
  return Status::Ok();
}

}  // namespace

std::array<std::uint8_t, 3> ObjectColour(std::size_t k) {
  static constexpr std::array<std::uint8_t, 3> kPalette[] = {
      {230, 25, 75},  {60, 180, 75},   {255, 225, 25}, {0, 130, 200},
      {245, 130, 48}, {145, 30, 180},  {70, 240, 240}, {240, 50, 230},
      {210, 245, 60}, {250, 190, 212}, {0, 128, 128},  {170, 110, 40}};
  return kPalette[k % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

StatusOr<std::string> RenderScene(const Cloud& cloud, const std::vector<SceneObject>& objects,
                                  const std::vector<std::string>& labels, const RenderOptions& o) {
  AFF_RETURN_IF_ERROR(CheckOptions(o));
  const ViewFrame frame = MakeFrame(o.up);
  const std::size_t n = cloud.points.size();
  // Owner object of every point (-1: background).
  std::vector<int> owner(n, -1);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    for (std::uint32_t i : objects[k].indices) {
      if (i < n) owner[i] = static_cast<int>(k);
    }
  }
  auto drawable = [&](std::size_t i) {
    return cloud.points[i].allFinite() && cloud.points[i].z() <= o.max_depth;
  };
  // Extent (in view coordinates right/up/forward) of the objects, or of everything.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  bool any_object = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (owner[i] >= 0 && drawable(i)) any_object = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!drawable(i) || (any_object && owner[i] < 0)) continue;
    const Point& p = cloud.points[i];
    const Eigen::Vector3f v(frame.right.dot(p), frame.up.dot(p), frame.forward.dot(p));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (!(lo.array() <= hi.array()).all()) return InvalidArgument("nothing to render");
  lo.array() -= o.margin;
  hi.array() += o.margin;
  const int title = (kGlyphHeight + 4) * o.text_scale;  // band for the panel's name
  const float usable_h = static_cast<float>(o.panel_height - title);
  const float scale = std::max({(hi.x() - lo.x()) / static_cast<float>(o.panel_width),
                                (hi.z() - lo.z()) / usable_h, (hi.y() - lo.y()) / usable_h});
  const Eigen::Vector3f mid = 0.5f * (lo + hi);

  Panel top(o.panel_width, o.panel_height), front(o.panel_width, o.panel_height);
  auto to_pixel = [&](float across, float upwards, float centre_across, float centre_up, int* x,
                      int* y) {
    *x = static_cast<int>(std::floor((across - centre_across) / scale + 0.5f * o.panel_width));
    *y = static_cast<int>(std::floor(title + 0.5f * usable_h - (upwards - centre_up) / scale));
  };
  // Label anchors: per object and panel, the topmost pixel row and the mean column.
  struct Anchor {
    int top = std::numeric_limits<int>::max();
    double x_sum = 0;
    long count = 0;
  };
  std::vector<Anchor> top_anchor(objects.size()), front_anchor(objects.size());
  const float height_range = std::max(hi.y() - lo.y(), 1e-3f);
  const float depth_range = std::max(hi.z() - lo.z(), 1e-3f);
  for (std::size_t i = 0; i < n; ++i) {
    if (!drawable(i)) continue;
    const Point& p = cloud.points[i];
    const float r = frame.right.dot(p), u = frame.up.dot(p), f = frame.forward.dot(p);
    int tx, ty, fx, fy;
    to_pixel(r, f, mid.x(), mid.z(), &tx, &ty);
    to_pixel(r, u, mid.x(), mid.y(), &fx, &fy);
    std::array<std::uint8_t, 3> top_colour, front_colour;
    if (owner[i] >= 0) {
      top_colour = front_colour = ObjectColour(static_cast<std::size_t>(owner[i]));
      auto anchor = [](Anchor* a, int x, int y) {
        a->top = std::min(a->top, y);
        a->x_sum += x;
        ++a->count;
      };
      anchor(&top_anchor[static_cast<std::size_t>(owner[i])], tx, ty);
      anchor(&front_anchor[static_cast<std::size_t>(owner[i])], fx, fy);
    } else {
      // Grey, lighter when higher (top view) or nearer (front view).
      const float th = std::clamp((u - lo.y()) / height_range, 0.0f, 1.0f);
      const float fn = std::clamp((hi.z() - f) / depth_range, 0.0f, 1.0f);
      const auto g1 = static_cast<std::uint8_t>(70 + 110 * th);
      const auto g2 = static_cast<std::uint8_t>(70 + 110 * fn);
      top_colour = {g1, g1, g1};
      front_colour = {g2, g2, g2};
    }
    top.Splat(tx, ty, o.point_size, -u, top_colour);
    front.Splat(fx, fy, o.point_size, f, front_colour);
  }
  const int s = o.text_scale;
  top.Text(4 * s, 2 * s, "TOP", s, {235, 235, 235});
  front.Text(4 * s, 2 * s, "FRONT", s, {235, 235, 235});
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const std::string text =
        k < labels.size() && !labels[k].empty() ? labels[k] : "#" + std::to_string(k);
    for (auto [panel, anchor] : {std::pair{&top, &top_anchor[k]}, {&front, &front_anchor[k]}}) {
      if (anchor->count == 0) continue;
      const int w = TextWidth(text, s);
      const int x = std::clamp(static_cast<int>(anchor->x_sum / anchor->count) - w / 2, s,
                               std::max(s, panel->width() - w - s));
      const int y = std::clamp(anchor->top - (kGlyphHeight + 3) * s, title,
                               std::max(title, panel->height() - (kGlyphHeight + 1) * s));
      panel->Text(x, y, text, s, ObjectColour(k));
    }
  }
  // Side by side with a 4-pixel separator.
  const int gap = 4;
  const int width = 2 * o.panel_width + gap;
  std::vector<std::uint8_t> rgb(std::size_t(width) * o.panel_height * 3, 90);
  for (int y = 0; y < o.panel_height; ++y) {
    const std::size_t row = std::size_t(y) * width * 3, prow = std::size_t(y) * o.panel_width * 3;
    std::copy_n(&top.rgb()[prow], o.panel_width * 3, &rgb[row]);
    std::copy_n(&front.rgb()[prow], o.panel_width * 3, &rgb[row + (o.panel_width + gap) * 3]);
  }
  return EncodePng(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(o.panel_height),
                   rgb);
}

StatusOr<std::string> RenderScene(const Cloud& cloud, const SceneSegmentation& segmentation,
                                  const std::vector<std::string>& labels, RenderOptions options) {
  if (segmentation.has_support && options.up.norm() == 0) options.up = segmentation.support.normal;
  return RenderScene(cloud, segmentation.objects, labels, options);
}

}  // namespace affordance::core
