#include "eval/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/text_file.hpp"

namespace dsvio::eval {
namespace {

constexpr double kWidth = 820.0;
constexpr double kLeft = 80.0, kRight = 30.0;  // panel margins [px]
constexpr double kTopPanelY = 50.0, kTopPanelH = 520.0;
constexpr double kErrPanelY = 630.0, kErrPanelH = 200.0;
constexpr double kHeight = 880.0;
constexpr const char* kGtColor = "#222222";
constexpr const char* kEstColor = "#d62728";

std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}
std::string px(double v) { return fmt("%.2f", v); }

std::string escapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Axis range [lo, hi] in data units mapped to [p0, p1] pixels.
struct Axis {
  double lo, hi, p0, p1;
  double map(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

// 1, 2 or 5 times a power of ten, giving about `target` intervals over `range`.
double niceStep(double range, double target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// Ticks, tick labels and grid lines of one axis; `horizontal` is the x axis (labels below).
void drawTicks(std::string& svg, const Axis& a, const Axis& other, bool horizontal) {
  const double step = niceStep(a.hi - a.lo, horizontal ? 8.0 : 6.0);
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + step * 1e-9; v += step) {
    const double p = a.map(v);
    const std::string label = tickLabel(v, step);
    if (horizontal) {
      svg += "<line x1=\"" + px(p) + "\" y1=\"" + px(other.p0) + "\" x2=\"" + px(p) + "\" y2=\"" +
             px(other.p1) + "\" class=\"grid\"/>\n";
      svg += "<text x=\"" + px(p) + "\" y=\"" + px(other.p0 + 16) + "\" text-anchor=\"middle\">" +
             label + "</text>\n";
    } else {
      svg += "<line x1=\"" + px(other.p0) + "\" y1=\"" + px(p) + "\" x2=\"" + px(other.p1) +
             "\" y2=\"" + px(p) + "\" class=\"grid\"/>\n";
      svg += "<text x=\"" + px(other.p0 - 6) + "\" y=\"" + px(p + 4) + "\" text-anchor=\"end\">" +
             label + "</text>\n";
    }
  }
}

void drawFrame(std::string& svg, const Axis& x, const Axis& y, const std::string& x_label,
               const std::string& y_label) {
  drawTicks(svg, x, y, true);
  drawTicks(svg, y, x, false);
  svg += "<rect x=\"" + px(x.p0) + "\" y=\"" + px(y.p1) + "\" width=\"" + px(x.p1 - x.p0) +
         "\" height=\"" + px(y.p0 - y.p1) + "\" class=\"frame\"/>\n";
  svg += "<text x=\"" + px(0.5 * (x.p0 + x.p1)) + "\" y=\"" + px(y.p0 + 36) +
         "\" text-anchor=\"middle\">" + x_label + "</text>\n";
  const double cy = 0.5 * (y.p0 + y.p1);
  svg += "<text x=\"" + px(x.p0 - 58) + "\" y=\"" + px(cy) + "\" text-anchor=\"middle\" " +
         "transform=\"rotate(-90 " + px(x.p0 - 58) + " " + px(cy) + ")\">" + y_label + "</text>\n";
}

template <typename GetX, typename GetY>
std::string polyline(size_t n, GetX gx, GetY gy, const Axis& x, const Axis& y, const char* color,
                     const char* id) {
  std::string s = "<polyline id=\"" + std::string(id) + "\" fill=\"none\" stroke=\"" + color +
                  "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
  for (size_t k = 0; k < n; ++k) {
    s += px(x.map(gx(k))) + "," + px(y.map(gy(k)));
    s += k + 1 < n ? " " : "";
  }
  return s + "\"/>\n";
}

std::string circle(double cx, double cy, const char* color) {
  return "<circle cx=\"" + px(cx) + "\" cy=\"" + px(cy) + "\" r=\"5\" fill=\"white\" stroke=\"" +
         color + "\" stroke-width=\"2\"/>\n";
}

void drawTopView(std::string& svg, const std::vector<PosePair>& pairs) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const PosePair& p : pairs) {
    for (const Eigen::Vector3d& v : {p.groundtruth.p_IinG, p.estimate.p_IinG}) {
      xmin = std::min(xmin, v.x()), xmax = std::max(xmax, v.x());
      ymin = std::min(ymin, v.y()), ymax = std::max(ymax, v.y());
    }
  }
  // Equal scale: one metre is the same number of pixels on both axes; the tighter axis decides.
  const double pw = kWidth - kLeft - kRight, ph = kTopPanelH;
  const double span = std::max({xmax - xmin, ymax - ymin, 1e-3}) * 1.08;
  const double m_per_px = std::max(span / pw, span / ph);
  const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  const Axis x{cx - 0.5 * pw * m_per_px, cx + 0.5 * pw * m_per_px, kLeft, kLeft + pw};
  const Axis y{cy - 0.5 * ph * m_per_px, cy + 0.5 * ph * m_per_px, kTopPanelY + ph, kTopPanelY};
  drawFrame(svg, x, y, "x [m]", "y [m]");
  const size_t n = pairs.size();
  svg += polyline(
      n, [&](size_t k) { return pairs[k].groundtruth.p_IinG.x(); },
      [&](size_t k) { return pairs[k].groundtruth.p_IinG.y(); }, x, y, kGtColor, "groundtruth");
  svg += polyline(
      n, [&](size_t k) { return pairs[k].estimate.p_IinG.x(); },
      [&](size_t k) { return pairs[k].estimate.p_IinG.y(); }, x, y, kEstColor, "estimate");
  svg += circle(x.map(pairs[0].groundtruth.p_IinG.x()), y.map(pairs[0].groundtruth.p_IinG.y()),
                kGtColor);
  svg +=
      circle(x.map(pairs[0].estimate.p_IinG.x()), y.map(pairs[0].estimate.p_IinG.y()), kEstColor);
  // Legend, top-left inside the panel.
  const double lx = kLeft + 12, ly = kTopPanelY + 12;
  svg += "<rect x=\"" + px(lx) + "\" y=\"" + px(ly) +
         "\" width=\"190\" height=\"64\" fill=\"white\" fill-opacity=\"0.85\" class=\"frame\"/>\n";
  const char* colors[] = {kGtColor, kEstColor};
  const char* names[] = {"ground truth", "estimate (aligned)"};
  for (int i = 0; i < 2; ++i) {
    const double yy = ly + 16 + 18 * i;
    svg += "<line x1=\"" + px(lx + 8) + "\" y1=\"" + px(yy) + "\" x2=\"" + px(lx + 36) +
           "\" y2=\"" + px(yy) + "\" stroke=\"" + colors[i] + "\" stroke-width=\"2\"/>\n";
    svg += "<text x=\"" + px(lx + 44) + "\" y=\"" + px(yy + 4) + "\">" + names[i] + "</text>\n";
  }
  svg += circle(lx + 22, ly + 52, "#555555");
  svg += "<text x=\"" + px(lx + 44) + "\" y=\"" + px(ly + 56) + "\">start</text>\n";
}

void drawErrorPanel(std::string& svg, const std::vector<PosePair>& pairs) {
  const size_t n = pairs.size();
  std::vector<double> t_s(n), err(n);
  double emax = 0.0;
  for (size_t k = 0; k < n; ++k) {
    t_s[k] = nsToSec(pairs[k].t_ns - pairs[0].t_ns);
    err[k] = (pairs[k].groundtruth.p_IinG - pairs[k].estimate.p_IinG).norm();
    emax = std::max(emax, err[k]);
  }
  const double tmax = std::max(t_s.back(), 1e-3);
  const double ehi = emax > 0.0 ? emax * 1.1 : 1e-3;
  const Axis x{0.0, tmax, kLeft, kWidth - kRight};
  const Axis y{0.0, ehi, kErrPanelY + kErrPanelH, kErrPanelY};
  drawFrame(svg, x, y, "time [s]", "position error [m]");
  svg += polyline(
      n, [&](size_t k) { return t_s[k]; }, [&](size_t k) { return err[k]; }, x, y, kEstColor,
      "position_error");
}

}  // namespace

std::string renderSvgPlot(const std::vector<PosePair>& aligned_pairs,
                          const SvgPlotOptions& options) {
  std::string svg;
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(kWidth) + "\" height=\"" +
         px(kHeight) + "\" viewBox=\"0 0 " + px(kWidth) + " " + px(kHeight) + "\">\n";
  svg +=
      "<style>text{font-family:sans-serif;font-size:12px;fill:#222}"
      ".grid{stroke:#e4e4e4;stroke-width:1}.frame{fill:none;stroke:#444;stroke-width:1}"
      ".title{font-size:15px;font-weight:bold}</style>\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!options.title.empty()) {
    svg += "<text x=\"" + px(kLeft) + "\" y=\"28\" class=\"title\">" + escapeXml(options.title) +
           "</text>\n";
  }
  if (aligned_pairs.empty()) {
    svg += "<text x=\"" + px(kLeft) + "\" y=\"80\">no matched poses</text>\n";
  } else {
    drawTopView(svg, aligned_pairs);
    svg += "<text x=\"" + px(kLeft) + "\" y=\"" + px(kErrPanelY - 12) +
           "\" class=\"title\">position error over time</text>\n";
    drawErrorPanel(svg, aligned_pairs);
  }
  svg += "</svg>\n";
  return svg;
}

Status writeSvgPlot(const std::filesystem::path& path, const std::vector<PosePair>& aligned_pairs,
                    const SvgPlotOptions& options) {
  if (aligned_pairs.empty()) return makeError(path.string(), "no matched poses to plot");
  return writeFileAtomically(path, renderSvgPlot(aligned_pairs, options));
}

}  // namespace dsvio::eval
