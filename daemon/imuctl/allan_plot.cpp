#include "allan_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace imud::imuctl {

std::string allan_svg(const std::string& title, const std::string& unit, const std::vector<AllanCurve>& curves) {
  constexpr double kWidth = 720, kHeight = 480, kLeft = 80, kRight = 20, kTop = 40, kBottom = 50;
  double tau_min = std::numeric_limits<double>::max(), tau_max = 0, dev_min = tau_min, dev_max = 0;
  for (const auto& c : curves)
    for (const auto& p : c.points) {
      if (!(p.deviation > 0)) continue;
      tau_min = std::min(tau_min, p.tau_s);
      tau_max = std::max(tau_max, p.tau_s);
      dev_min = std::min(dev_min, std::max(p.lower, p.deviation / 10));
      dev_max = std::max(dev_max, p.upper);
    }
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\" height=\"480\" font-family=\"sans-serif\" "
                    "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  char line[512];
  if (!(tau_max > 0) || !(dev_max > 0)) return svg + "<text x=\"20\" y=\"40\">no data</text>\n</svg>\n";
  const double lx0 = std::floor(std::log10(tau_min)), lx1 = std::ceil(std::log10(tau_max));
  const double ly0 = std::floor(std::log10(dev_min)), ly1 = std::ceil(std::log10(dev_max));
  const auto x = [&](double tau) { return kLeft + (std::log10(tau) - lx0) / (lx1 - lx0) * (kWidth - kLeft - kRight); };
  const auto y = [&](double dev) { return kHeight - kBottom - (std::log10(dev) - ly0) / (ly1 - ly0) * (kHeight - kTop - kBottom); };
  for (double d = lx0; d <= lx1; ++d) {
    std::snprintf(line, sizeof line,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"middle\">1e%g</text>\n",
                  x(std::pow(10, d)), kTop, x(std::pow(10, d)), kHeight - kBottom, x(std::pow(10, d)), kHeight - kBottom + 16, d);
    svg += line;
  }
  for (double d = ly0; d <= ly1; ++d) {
    std::snprintf(line, sizeof line,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"end\">1e%g</text>\n",
                  kLeft, y(std::pow(10, d)), kWidth - kRight, y(std::pow(10, d)), kLeft - 6, y(std::pow(10, d)) + 4, d);
    svg += line;
  }
  std::snprintf(line, sizeof line,
                "<text x=\"%.1f\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">%s</text>\n<text x=\"%.1f\" y=\"%.1f\" "
                "text-anchor=\"middle\">tau [s]</text>\n<text x=\"16\" y=\"%.1f\" transform=\"rotate(-90 16 %.1f)\" "
                "text-anchor=\"middle\">Allan deviation [%s]</text>\n",
                kWidth / 2, title.c_str(), (kWidth + kLeft) / 2, kHeight - 10, kHeight / 2, kHeight / 2, unit.c_str());
  svg += line;
  static const char* const kColors[] = {"#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b"};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const char* color = kColors[c % 6];
    std::string path;
    for (const auto& p : curves[c].points) {
      if (!(p.deviation > 0)) continue;
      std::snprintf(line, sizeof line, "%s%.1f,%.1f", path.empty() ? "" : " ", x(p.tau_s), y(p.deviation));
      path += line;
      std::snprintf(line, sizeof line,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-opacity=\"0.35\"/>\n",
                    x(p.tau_s), y(std::max(p.lower, std::pow(10, ly0))), x(p.tau_s), y(p.upper), color);
      svg += line;
    }
    svg += "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" + std::string(color) + "\" points=\"" + path + "\"/>\n";
    std::snprintf(line, sizeof line, "<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\">%s</text>\n", kWidth - kRight - 60,
                  kTop + 16.0 * static_cast<double>(c + 1), color, curves[c].label.c_str());
    svg += line;
  }
  return svg + "</svg>\n";
}

}  // namespace imud::imuctl
