#include "client/open_set_svg.h"

#include <cstdio>
#include <sstream>

namespace affordance::client {
namespace {

constexpr int kLeft = 60, kTop = 40, kSide = 320;

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

int X(double v) { return kLeft + static_cast<int>(v * kSide); }
int Y(double v) { return kTop + kSide - static_cast<int>(v * kSide); }

// A white unit square plot with ticks every 0.2 and the axis names.
std::string Frame(const std::string& title, const std::string& x_name, const std::string& y_name,
                  double y_max) {
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kLeft + kSide + 30 << "' height='"
      << kTop + kSide + 50
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n<text x='10' y='20' font-size='14'>"
      << title << "</text>\n<rect x='" << kLeft << "' y='" << kTop << "' width='" << kSide
      << "' height='" << kSide << "' fill='none' stroke='#444'/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double t = i / 5.0;
    svg << "<line x1='" << X(t) << "' y1='" << Y(0) << "' x2='" << X(t) << "' y2='" << Y(1)
        << "' stroke='#eee'/>\n<text x='" << X(t) - 8 << "' y='" << Y(0) + 15 << "'>" << Fixed(t, 1)
        << "</text>\n<text x='" << kLeft - 35 << "' y='" << Y(t) + 4 << "'>"
        << Fixed(t * y_max, y_max < 1 ? 2 : 1) << "</text>\n";
  }
  svg << "<text x='" << X(0.4) << "' y='" << Y(0) + 35 << "'>" << x_name
      << "</text>\n<text x='12' y='" << kTop - 8 << "'>" << y_name << "</text>\n";
  return svg.str();
}

}  // namespace

std::string RiskCoverageSvg(const std::vector<core::OpenSetOutcome>& outcomes,
                            const std::string& title) {
  const std::vector<core::RiskCoveragePoint> curve = core::RiskCoverage(outcomes);
  double max_risk = 0.05;
  for (const auto& p : curve) max_risk = std::max(max_risk, p.risk);
  max_risk = std::min(1.0, max_risk * 1.1);
  std::ostringstream svg;
  svg << Frame(title, "coverage (answers kept, most confident first)", "risk (wrong answers)",
               max_risk)
      << "<polyline fill='none' stroke='#27a' stroke-width='2' points='" << X(0) << ","
      << Y(curve.empty() ? 0 : curve.front().risk / max_risk);
  for (const auto& p : curve) svg << " " << X(p.coverage) << "," << Y(p.risk / max_risk);
  svg << "'/>\n</svg>\n";
  return svg.str();
}

std::string ReliabilitySvg(const std::vector<core::OpenSetOutcome>& outcomes,
                           const std::string& title) {
  const std::vector<core::ReliabilityBin> bins = core::Reliability(outcomes, 10);
  const core::OpenSetMetrics metrics = core::ComputeOpenSetMetrics(outcomes);
  std::ostringstream svg;
  svg << Frame(title + " (ECE " + Fixed(metrics.ece, 3) + ")", "confidence", "observed accuracy",
               1.0)
      << "<line x1='" << X(0) << "' y1='" << Y(0) << "' x2='" << X(1) << "' y2='" << Y(1)
      << "' stroke='#999' stroke-dasharray='4,3'/>\n";
  for (const auto& b : bins) {
    if (!b.count) continue;
    const int width = X(b.high) - X(b.low) - 2;
    svg << "<rect x='" << X(b.low) + 1 << "' y='" << Y(b.accuracy) << "' width='" << width
        << "' height='" << Y(0) - Y(b.accuracy)
        << "' fill='#7ac' fill-opacity='0.7'/>\n<circle cx='" << X(b.mean_confidence) << "' cy='"
        << Y(b.accuracy) << "' r='3' fill='#c33'/>\n<text x='" << X(b.low) + 3 << "' y='"
        << Y(0) - 4 << "' font-size='9'>" << b.count << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace affordance::client
