#include "eval/svg_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_data.hpp"
#include "trajectory_fixtures.hpp"

namespace dsvio::eval {
namespace {

// Minimal XML well-formedness check: tags nest and close, attribute quotes pair up, '&' only
// starts an entity. Returns "" when fine, else what is wrong.
std::string xmlProblem(const std::string& doc) {
  std::vector<std::string> open;
  size_t pos = 0;
  while (true) {
    const size_t lt = doc.find('<', pos);
    const std::string text =
        doc.substr(pos, lt == std::string::npos ? std::string::npos : lt - pos);
    for (size_t a = text.find('&'); a != std::string::npos; a = text.find('&', a + 1)) {
      const size_t semi = text.find(';', a);
      if (semi == std::string::npos || semi - a > 6) return "bare & in text";
    }
    if (lt == std::string::npos) break;
    const size_t gt = doc.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag";
    const std::string tag = doc.substr(lt + 1, gt - lt - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unbalanced quotes in <" + tag;
    const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unexpected </" + tag.substr(1);
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(name);
    }
    pos = gt + 1;
  }
  return open.empty() ? "" : "unclosed <" + open.back();
}

// Pixel coordinates of the polyline with the given id.
std::vector<std::pair<double, double>> polylinePoints(const std::string& svg,
                                                      const std::string& id) {
  std::vector<std::pair<double, double>> pts;
  const size_t at = svg.find("<polyline id=\"" + id + "\"");
  if (at == std::string::npos) return pts;
  const size_t start = svg.find("points=\"", at) + 8;
  std::stringstream ss(svg.substr(start, svg.find('"', start) - start));
  std::string xy;
  while (ss >> xy) {
    const size_t comma = xy.find(',');
    pts.emplace_back(std::stod(xy.substr(0, comma)), std::stod(xy.substr(comma + 1)));
  }
  return pts;
}

std::vector<PosePair> rectanglePairs() {
  // Ground truth around a 1 m × 2 m rectangle (x × y); estimate shifted by 0.05 m.
  const std::vector<Eigen::Vector2d> corners = {{0, 0}, {1, 0}, {1, 2}, {0, 2}, {0, 0}};
  std::vector<PosePair> pairs;
  TimeNs t = test::kEpoch_ns;
  for (size_t c = 0; c + 1 < corners.size(); ++c) {
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector2d xy = corners[c] + (corners[c + 1] - corners[c]) * (k / 10.0);
      PosePair p;
      p.t_ns = t;
      t += 100'000'000;
      p.groundtruth.p_IinG = Eigen::Vector3d(xy.x(), xy.y(), 1.0);
      p.estimate.p_IinG = p.groundtruth.p_IinG + Eigen::Vector3d(0.05, 0.0, 0.0);
      pairs.push_back(p);
    }
  }
  return pairs;
}

TEST(SvgPlot, WellFormedWithBothTrajectoriesAndErrorCurve) {
  const std::string svg = renderSvgPlot(rectanglePairs(), {"MH_01 <se3> & more"});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(xmlProblem(svg), "");
  EXPECT_EQ(polylinePoints(svg, "groundtruth").size(), 40u);
  EXPECT_EQ(polylinePoints(svg, "estimate").size(), 40u);
  EXPECT_EQ(polylinePoints(svg, "position_error").size(), 40u);
  EXPECT_NE(svg.find("MH_01 &lt;se3&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("ground truth"), std::string::npos);  // legend
  EXPECT_NE(svg.find("x [m]"), std::string::npos);
  EXPECT_NE(svg.find("time [s]"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\0'), 0);
}

TEST(SvgPlot, TopViewHasEqualAxisScale) {
  const auto pts = polylinePoints(renderSvgPlot(rectanglePairs()), "groundtruth");
  ASSERT_FALSE(pts.empty());
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& [x, y] : pts) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  // The rectangle is 1 m wide and 2 m tall: so must its picture be, pixel for pixel.
  EXPECT_NEAR((x1 - x0) / (y1 - y0), 0.5, 1e-3);
  // y grows upwards: the first point (y = 0) is drawn below the top edge (y = 2).
  EXPECT_GT(pts.front().second, y0 + 0.9 * (y1 - y0));
}

TEST(SvgPlot, WritesTheFileAtomically) {
  const auto dir = dsvio::test::scratchDir("svg_plot");
  const auto path = dir / "plot.svg";
  ASSERT_TRUE(writeSvgPlot(path, rectanglePairs()).isOk());
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(xmlProblem(ss.str()), "");
  EXPECT_EQ(ss.str(), renderSvgPlot(rectanglePairs()));
  EXPECT_FALSE(std::filesystem::exists(dir / "plot.svg.tmp"));

  const Status empty = writeSvgPlot(dir / "empty.svg", {});
  ASSERT_FALSE(empty.isOk());
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.svg"));
  const Status bad_dir = writeSvgPlot(dir / "no_such_dir" / "p.svg", rectanglePairs());
  ASSERT_FALSE(bad_dir.isOk());
  EXPECT_NE(bad_dir.message().find("no_such_dir/p.svg"), std::string::npos) << bad_dir.message();
}

}  // namespace
}  // namespace dsvio::eval
