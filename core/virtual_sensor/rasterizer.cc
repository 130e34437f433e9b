#include "core/virtual_sensor/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/virtual_sensor/scene_faces.h"

namespace affordance::core {
namespace {

// One triangle on the screen, in double and relative to its first vertex: (x, y) = (u, v) -
// origin. Slivers (a finely tessellated cylinder's cap) have areas far below a pixel, where float
// edge functions cancel.
struct ScreenTriangle {
  double ox, oy;
  // Edge function of the edge opposite vertex i, normalised to the barycentric weight of vertex
  // i: w_i = a_i x + b_i y + c_i.
  double a[3], b[3], c[3];
  double za, zb, zc;   // 1/z = za x + zb y + zc (1/z is affine in screen space)
  double pixels;       // the area in pixels, about the number of centres covered
  int u0, u1, v0, v1;  // the pixel centres of the bounding box inside the image
};

// std::floor and std::ceil as int for |x| < 2^31 (what the library's SSE2 sequences cost several
// times over): the conversion truncates towards zero, then steps to the integer below or above.
int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
int CeilInt(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

// False when the triangle draws nothing: a vertex nearer than kRasterNearPlaneM, edge-on or
// degenerate, or no pixel centre in its bounding box.
bool SetUp(const std::array<Eigen::Vector3f, 3>& corner, const CameraIntrinsics& k, ImageSize size,
           ScreenTriangle* t) {
  for (const Eigen::Vector3f& c : corner)
    if (c.z() < kRasterNearPlaneM) return false;
  double x[3], y[3], inv_z[3];
  for (int i = 0; i < 3; ++i) {
    inv_z[i] = 1.0 / corner[i].z();
    x[i] = k.fx * corner[i].x() * inv_z[i] + k.cx;
    y[i] = k.fy * corner[i].y() * inv_z[i] + k.cy;
  }
  // Clamped to just outside the image before rounding (a vertex near the camera plane projects
  // far out; NaN clamps too and fails the area test below).
  const double width = size.width, height = size.height;
  t->u0 = std::max(0, CeilInt(std::max(-1.0, std::min({x[0], x[1], x[2]}))));
  t->u1 = std::min(size.width - 1, FloorInt(std::min(width, std::max({x[0], x[1], x[2]}))));
  t->v0 = std::max(0, CeilInt(std::max(-1.0, std::min({y[0], y[1], y[2]}))));
  t->v1 = std::min(size.height - 1, FloorInt(std::min(height, std::max({y[0], y[1], y[2]}))));
  if (t->u0 > t->u1 || t->v0 > t->v1) return false;
  t->ox = x[0], t->oy = y[0];
  for (int i = 0; i < 3; ++i) x[i] -= t->ox, y[i] -= t->oy;
  const double area = x[1] * y[2] - y[1] * x[2];
  if (!(std::abs(area) > 1e-12)) return false;
  t->pixels = std::abs(area) / 2;
  const double inv_area = 1 / area;
  for (int i = 0; i < 3; ++i) {
    const int s = (i + 1) % 3, e = (i + 2) % 3;
    t->a[i] = (y[s] - y[e]) * inv_area;
    t->b[i] = (x[e] - x[s]) * inv_area;
    t->c[i] = (x[s] * y[e] - y[s] * x[e]) * inv_area;
  }
  t->za = t->a[0] * inv_z[0] + t->a[1] * inv_z[1] + t->a[2] * inv_z[2];
  t->zb = t->b[0] * inv_z[0] + t->b[1] * inv_z[1] + t->b[2] * inv_z[2];
  t->zc = t->c[0] * inv_z[0] + t->c[1] * inv_z[1] + t->c[2] * inv_z[2];
  return true;
}

// The coverage test every traversal applies: the pixel centre (u, v) is drawn when every edge
// function is >= 0 there, evaluated in this one order. Both faces are drawn (no culling), and a
// centre on an edge shared by two triangles is drawn by both (the nearer wins).
bool Covers(const ScreenTriangle& t, int u, int v) {
  const double x = u - t.ox, y = v - t.oy;
  return t.a[0] * x + t.b[0] * y + t.c[0] >= 0 && t.a[1] * x + t.b[1] * y + t.c[1] >= 0 &&
         t.a[2] * x + t.b[2] * y + t.c[2] >= 0;
}

// The render's buffers as plain pointers (a face written through DepthRender could alias its
// size, so every pixel would reload it), and the face being drawn.
struct Target {
  float* depth;
  std::int32_t* face;
  std::size_t width;
  std::int32_t current;
};

// The z-test at a covered pixel centre.
void Draw(const ScreenTriangle& t, int u, int v, const Target& out) {
  const double iz = t.za * (u - t.ox) + t.zb * (v - t.oy) + t.zc;
  if (!(iz > 0)) return;
  const float z = static_cast<float>(1.0 / iz);
  const std::size_t i = std::size_t(v) * out.width + u;
  if (z < out.depth[i]) {
    out.depth[i] = z;
    out.face[i] = out.current;
  }
}

// Solving an edge for where it crosses a line rounds differently from evaluating it (Covers); the
// difference is a few double ulps times the edge's slope against the line, orders of magnitude
// below this many pixels for projected float vertices. Pixel centres this close to a solved end
// are tested with Covers, the ones further inside are covered.
constexpr double kSolveSlackPx = 1e-3;

// The covered pixel centres of one row (kColumns false: fixed = v, walking u) or one column
// (kColumns true: fixed = u, walking v): the interval where every edge function is >= 0, solved
// per edge, so a sliver costs its few pixels rather than its bounding box. `inv_along[i]` is
// 1 / (the coefficient of edge i along the line), 0 where it is 0.
template <bool kColumns>
void DrawLine(const ScreenTriangle& t, const double inv_along[3], int fixed, const Target& out) {
  const double* along = kColumns ? t.b : t.a;
  const double* across = kColumns ? t.a : t.b;
  const double origin = kColumns ? t.oy : t.ox;
  const int first_pixel = kColumns ? t.v0 : t.u0, last_pixel = kColumns ? t.v1 : t.u1;
  const double f = fixed - (kColumns ? t.ox : t.oy);
  double lo = first_pixel - origin, hi = last_pixel - origin;
  for (int i = 0; i < 3; ++i) {
    const double w = across[i] * f + t.c[i];  // edge function at the line's origin
    if (along[i] > 0) {
      lo = std::max(lo, -w * inv_along[i]);
    } else if (along[i] < 0) {
      hi = std::min(hi, -w * inv_along[i]);
    } else if (w < 0) {
      return;  // parallel to the line and outside: Covers evaluates the same w
    }
  }
  if (!(lo <= hi + 2 * kSolveSlackPx)) return;
  lo += origin, hi += origin;
  // lo and hi now lie within the bounding box's pixels, give or take the slack.
  int first = std::max(first_pixel, CeilInt(lo - kSolveSlackPx));
  int last = std::min(last_pixel, FloorInt(hi + kSolveSlackPx));
  // Only the end pixels can lie within the slack of an end.
  auto covers = [&](int p) { return kColumns ? Covers(t, fixed, p) : Covers(t, p, fixed); };
  if (first <= last && first - lo < kSolveSlackPx && !covers(first)) ++first;
  if (first <= last && hi - last < kSolveSlackPx && !covers(last)) --last;
  for (int p = first; p <= last; ++p) kColumns ? Draw(t, fixed, p, out) : Draw(t, p, fixed, out);
}

template <bool kColumns>
void DrawLines(const ScreenTriangle& t, const Target& out) {
  const double* along = kColumns ? t.b : t.a;
  double inv_along[3];
  for (int i = 0; i < 3; ++i) inv_along[i] = along[i] != 0 ? 1 / along[i] : 0;
  const int first = kColumns ? t.u0 : t.v0, last = kColumns ? t.u1 : t.v1;
  for (int line = first; line <= last; ++line) DrawLine<kColumns>(t, inv_along, line, out);
}

// Bounding boxes of at most this many pixel centres are tested centre by centre.
constexpr int kBoxTestPixels = 4;

}  // namespace

void Rasterize(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
               const CameraIntrinsics& k, ImageSize size, DepthRender* out,
               RasterTraversal traversal) {
  const SceneFaces faces = BeginRender(scene, camera_from_world, size, out);
  Target target{out->depth.data(), out->face.data(), std::size_t(size.width), 0};
  ScreenTriangle t;
  out->first_column = size.width, out->end_column = 0, out->first_row = size.height,
  out->end_row = 0;
  for (std::size_t f = 0; f < faces.corner.size(); ++f) {
    if (!SetUp(faces.corner[f], k, size, &t)) continue;
    out->first_column = std::min(out->first_column, t.u0);
    out->end_column = std::max(out->end_column, t.u1 + 1);
    out->first_row = std::min(out->first_row, t.v0);
    out->end_row = std::max(out->end_row, t.v1 + 1);
    target.current = static_cast<std::int32_t>(f);
    const int columns = t.u1 - t.u0 + 1, rows = t.v1 - t.v0 + 1;
    if (traversal == RasterTraversal::kRows) {
      DrawLines<false>(t, target);
    } else if (columns * rows <= kBoxTestPixels) {
      for (int v = t.v0; v <= t.v1; ++v)
        for (int u = t.u0; u <= t.u1; ++u)
          if (Covers(t, u, v)) Draw(t, u, v, target);
    } else if (rows - columns > t.pixels) {
      // Walking columns saves more line setups than it has pixels, each of which costs a
      // cache line of its own (a column strides across rows): slivers, not large triangles.
      DrawLines<true>(t, target);
    } else {
      DrawLines<false>(t, target);
    }
  }
}

}  // namespace affordance::core
