#include "drawing/eval_pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "drawing/canvas.h"

namespace affordance::drawing {
namespace {

std::string Percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", 100 * fraction);
  return text;
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

void Text(cairo_t* cr, double x, double baseline, const std::string& text) {
  cairo_move_to(cr, x, baseline);
  cairo_show_text(cr, text.c_str());
}

void Centred(cairo_t* cr, double centre_x, double baseline, const std::string& text) {
  Text(cr, centre_x - TextWidth(cr, text) / 2, baseline, text);
}

void Font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// A canvas sized only once the text is measured: a scratch surface for measuring.
double MeasureWidest(const std::vector<std::string>& texts, double size) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 8, 8);
  cairo_t* cr = cairo_create(scratch);
  Font(cr, size);
  double widest = 0;
  for (const std::string& t : texts) widest = std::max(widest, TextWidth(cr, t));
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  return widest;
}

std::string MethodName(const core::EvalReport& r) { return r.similarity + " / " + r.learner; }

}  // namespace

core::Status DrawConfusion(const core::EvalReport& r, const std::string& path) {
  std::set<std::string> names;
  for (const auto& [truth, row] : r.confusion) {
    names.insert(truth);
    for (const auto& [predicted, count] : row) names.insert(predicted);
  }
  if (names.empty()) return core::InvalidArgument("the report has no confusion matrix");
  const std::vector<std::string> classes(names.begin(), names.end());
  const int n = static_cast<int>(classes.size());  // columns: every label set true or answered
  std::vector<std::string> rows;                   // rows: the true label sets only
  for (const auto& [truth, row] : r.confusion) rows.push_back(truth);
  const int m = static_cast<int>(rows.size());
  const double label_w = MeasureWidest(classes, 13) + 16;
  const double cell = std::max(72.0, label_w);  // a class name fits across its column
  const double left = 40 + label_w;
  const std::string folds =
      r.folds > 1 ? " (summed over " + std::to_string(r.folds) + " folds)" : "";
  const std::string subtitle = "accuracy " + Percent(r.accuracy) + " of " +
                               std::to_string(r.n_test) + " test objects" + folds;
  const std::string kept = core::KeptSummary(r);
  const double title_w = std::max(MeasureWidest({subtitle, kept}, 13),
                                  MeasureWidest({"Confusion matrix: " + MethodName(r)}, 16) * 1.1);
  const double top = 130;
  const int width = static_cast<int>(std::max(left + n * cell + 30, title_w + 30));
  const int height = static_cast<int>(top + m * cell + 50);
  AFF_ASSIGN_OR_RETURN(const std::unique_ptr<Canvas> canvas, Canvas::Create(path, width, height));
  cairo_t* cr = canvas->cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  Font(cr, 16, true);
  Text(cr, 12, 24, "Confusion matrix: " + MethodName(r));
  Font(cr, 13);
  Text(cr, 12, 46, subtitle);
  Text(cr, 12, 64, kept);
  Font(cr, 13, true);
  Centred(cr, left + n * cell / 2, top - 40, "predicted label");
  cairo_save(cr);
  cairo_translate(cr, 18, top + m * cell / 2);
  cairo_rotate(cr, -M_PI / 2);
  Centred(cr, 0, 0, "true label");
  cairo_restore(cr);
  Font(cr, 13);
  for (int j = 0; j < n; ++j) Centred(cr, left + (j + 0.5) * cell, top - 10, classes[j]);
  for (int i = 0; i < m; ++i) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    Font(cr, 13);  // the cells of the row above set smaller sizes
    Text(cr, left - label_w + 4, top + (i + 0.5) * cell + 5, rows[i]);
    const auto row = r.confusion.find(rows[i]);
    int row_total = 0;
    if (row != r.confusion.end()) {
      for (const auto& [p, c] : row->second) row_total += c;
    }
    for (int j = 0; j < n; ++j) {
      int count = 0;
      if (row != r.confusion.end()) {
        const auto it = row->second.find(classes[j]);
        if (it != row->second.end()) count = it->second;
      }
      const double share = row_total > 0 ? static_cast<double>(count) / row_total : 0;
      const double x = left + j * cell, y = top + i * cell;
      // Diagonal green, off-diagonal red, deeper with the share of the row; empty cells white.
      const double t = 0.15 + 0.85 * share;
      if (count == 0) {
        cairo_set_source_rgb(cr, 1, 1, 1);
      } else if (rows[i] == classes[j]) {
        cairo_set_source_rgb(cr, 1 - 0.8 * t, 1 - 0.35 * t, 1 - 0.8 * t);
      } else {
        cairo_set_source_rgb(cr, 1 - 0.1 * t, 1 - 0.75 * t, 1 - 0.75 * t);
      }
      cairo_rectangle(cr, x, y, cell, cell);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      const bool dark = count > 0 && t > 0.6;
      cairo_set_source_rgb(cr, dark ? 1 : 0.1, dark ? 1 : 0.1, dark ? 1 : 0.1);
      Font(cr, 16, true);
      Centred(cr, x + cell / 2, y + cell / 2, std::to_string(count));
      Font(cr, 11);
      if (row_total > 0) Centred(cr, x + cell / 2, y + cell / 2 + 18, Percent(share));
    }
  }
  Font(cr, 11);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  Text(cr, 12, height - 14, "cells: objects (share of the true label's row)");
  return canvas->Finish();
}

core::Status DrawMethodComparison(const std::vector<core::EvalReport>& reports, float voxel_m,
                                  const std::string& path) {
  if (reports.empty()) return core::InvalidArgument("no report to draw");
  std::vector<std::string> names;
  std::vector<std::string> learners;
  for (const auto& r : reports) {
    names.push_back(MethodName(r));
    if (std::find(learners.begin(), learners.end(), r.learner) == learners.end()) {
      learners.push_back(r.learner);
    }
  }
  const double bar = 20, gap = 8, left = MeasureWidest(names, 12) + 24, plot_w = 460;
  const double top = 96, plot_h = reports.size() * (bar + gap);
  const int width = static_cast<int>(left + plot_w + 230);
  const int height = static_cast<int>(top + plot_h + 70);
  AFF_ASSIGN_OR_RETURN(const std::unique_ptr<Canvas> canvas, Canvas::Create(path, width, height));
  cairo_t* cr = canvas->cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  static const double kColours[][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05},  {0.17, 0.63, 0.17},
                                       {0.84, 0.15, 0.16}, {0.58, 0.4, 0.74}, {0.55, 0.34, 0.29}};
  auto colour_of = [&](const std::string& learner) {
    const auto k = static_cast<std::size_t>(std::find(learners.begin(), learners.end(), learner) -
                                            learners.begin());
    return kColours[k % 6];
  };
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  Font(cr, 16, true);
  char voxel[48];
  std::snprintf(
      voxel, sizeof voxel, "voxel %s",
      voxel_m > 0 ? (std::to_string(static_cast<int>(std::lround(voxel_m * 1000))) + " mm").c_str()
                  : "none");
  Text(cr, 12, 24, std::string("Accuracy per method (") + voxel + ")");
  Font(cr, 11);
  Text(cr, 12, 44,
       "bar: accuracy; right: training instances the learner kept" +
           std::string(reports.front().folds > 1 ? " (per fold, on average)" : ""));
  // Axis: 0..100 % with grid lines every 10 %.
  for (int tick = 0; tick <= 100; tick += 10) {
    const double x = left + plot_w * tick / 100.0;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, x, top - 6);
    cairo_line_to(cr, x, top + plot_h);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    Centred(cr, x, top + plot_h + 16, std::to_string(tick) + "%");
  }
  Font(cr, 12, true);
  Centred(cr, left + plot_w / 2, top + plot_h + 36, "accuracy (predicted label set = true set)");
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const core::EvalReport& r = reports[i];
    const double y = top + i * (bar + gap);
    const double* c = colour_of(r.learner);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, left, y, plot_w * std::clamp(r.accuracy, 0.0, 1.0), bar);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    Font(cr, 12);
    Text(cr, 12, y + bar - 5, names[i]);
    Font(cr, 11, true);
    Text(cr, left + plot_w * std::clamp(r.accuracy, 0.0, 1.0) + 4, y + bar - 5,
         Percent(r.accuracy));
    Font(cr, 11);
    Text(cr, left + plot_w + 70, y + bar - 5, "kept " + core::KeptOf(r));
  }
  // Legend: one swatch per learner, under the title.
  double x = left;
  Font(cr, 12);
  for (const std::string& learner : learners) {
    const double* c = colour_of(learner);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, top - 26, 14, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    Text(cr, x + 19, top - 14, learner);
    x += 30 + TextWidth(cr, learner);
  }
  return canvas->Finish();
}

core::Status DrawMisclassified(const core::Points& points, const core::Misclassified& object,
                               const std::string& path) {
  std::vector<core::Point> finite;
  for (const core::Point& p : points) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.empty()) return core::InvalidArgument("no finite point to draw");
  Eigen::Vector3f low = finite.front(), high = finite.front();
  for (const core::Point& p : finite) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const std::string name = std::filesystem::path(object.path).filename().string();
  const std::string truth = "true: " + (object.truth.empty() ? "-" : object.truth);
  char answer[160];
  std::snprintf(answer, sizeof answer, "answered: %s (confidence %.2f)",
                object.answered.empty() ? "no answer" : object.answered.c_str(), object.confidence);
  const double side = 200, pad = 10, caption_h = 64;
  const double width = std::max(side, MeasureWidest({name, truth, answer}, 12) + 2 * pad);
  AFF_ASSIGN_OR_RETURN(
      const std::unique_ptr<Canvas> canvas,
      Canvas::Create(path, static_cast<int>(width), static_cast<int>(side + caption_h)));
  cairo_t* cr = canvas->cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Sensor frame: x right, y down, z along the optical axis.
  const double extent = std::max({high.x() - low.x(), high.y() - low.y(), 0.01f});
  const double scale = (side - 2 * pad) / extent;
  const double cx = width / 2, cy = side / 2;
  const double mx = (low.x() + high.x()) / 2, my = (low.y() + high.y()) / 2;
  const double depth = std::max(high.z() - low.z(), 1e-3f);
  std::sort(finite.begin(), finite.end(),
            [](const core::Point& a, const core::Point& b) { return a.z() > b.z(); });
  const double splat = std::clamp(scale * 0.006, 2.0, 6.0);
  for (const core::Point& p : finite) {
    const double t = (p.z() - low.z()) / depth;  // 0 nearest, 1 farthest
    cairo_set_source_rgb(cr, 0.08 + 0.55 * t, 0.25 + 0.5 * t, 0.55 + 0.35 * t);
    cairo_rectangle(cr, cx + (p.x() - mx) * scale - splat / 2,
                    cy + (p.y() - my) * scale - splat / 2, splat, splat);
    cairo_fill(cr);
  }
  // Scale bar, bottom left of the picture.
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, pad, side - pad);
  cairo_line_to(cr, pad + 0.05 * scale, side - pad);
  cairo_stroke(cr);
  Font(cr, 10);
  Text(cr, pad, side - pad - 5, "5 cm");
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  Font(cr, 12, true);
  Text(cr, pad, side + 16, name);
  Font(cr, 12);
  cairo_set_source_rgb(cr, 0.1, 0.45, 0.15);
  Text(cr, pad, side + 34, truth);
  cairo_set_source_rgb(cr, 0.75, 0.1, 0.1);
  Text(cr, pad, side + 52, answer);
  return canvas->Finish();
}

}  // namespace affordance::drawing
