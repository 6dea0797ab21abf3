#include "calibration_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "waverley/core/normal.hpp"

namespace waverley::bench {
namespace {

double median(std::vector<double> x) {
  if (x.empty()) return std::nan("");
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

double mean(const std::vector<int>& x) {
  if (x.empty()) return std::nan("");
  double s = 0.0;
  for (int v : x) s += v;
  return s / static_cast<double>(x.size());
}

}  // namespace

Prediction::Prediction(double mean_j, double std_j, std::vector<double> scenarios_j)
    : mean_(mean_j), std_(std_j), sorted_(std::move(scenarios_j)) {
  for (double& x : sorted_) {
    if (!std::isfinite(x)) x = std::numeric_limits<double>::infinity();
  }
  std::sort(sorted_.begin(), sorted_.end());
}

double Prediction::cdf(double x) const {
  if (!empirical()) {
    if (!(std_ > 0.0)) return x >= mean_ ? 1.0 : 0.0;
    return core::normal_cdf((x - mean_) / std_);
  }
  // Mid-rank: ties count half, so a measured value equal to every scenario gets 0.5.
  const auto lo = std::lower_bound(sorted_.begin(), sorted_.end(), x);
  const auto hi = std::upper_bound(sorted_.begin(), sorted_.end(), x);
  return (static_cast<double>(lo - sorted_.begin()) + 0.5 * static_cast<double>(hi - lo)) /
         static_cast<double>(sorted_.size());
}

double Prediction::quantile(double q) const {
  if (!empirical()) return mean_ + std_ * core::normal_quantile(q);
  // Type 7 (linear between order statistics), as the planner's own quantiles.
  const double h = q * static_cast<double>(sorted_.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted_.size()) return sorted_.back();
  return sorted_[i] + (h - static_cast<double>(i)) * (sorted_[i + 1] - sorted_[i]);
}

void Calibration::add(const Prediction& p, double measured_j) {
  ratio.push_back(measured_j / p.mean_j());
  pit.push_back(p.cdf(measured_j));
  const auto inside = [&](double level) {
    const double tail = 0.5 * (1.0 - level);
    return measured_j >= p.quantile(tail) && measured_j <= p.quantile(1.0 - tail) ? 1 : 0;
  };
  inside50.push_back(inside(0.50));
  inside90.push_back(inside(0.90));
  inside95.push_back(inside(0.95));
}

void Calibration::merge(const Calibration& other) {
  ratio.insert(ratio.end(), other.ratio.begin(), other.ratio.end());
  pit.insert(pit.end(), other.pit.begin(), other.pit.end());
  inside50.insert(inside50.end(), other.inside50.begin(), other.inside50.end());
  inside90.insert(inside90.end(), other.inside90.begin(), other.inside90.end());
  inside95.insert(inside95.end(), other.inside95.begin(), other.inside95.end());
}

CalibrationFigures figures(const Calibration& c) {
  CalibrationFigures f;
  f.flights = c.flights();
  f.median_ratio = median(c.ratio);
  f.coverage50 = mean(c.inside50);
  f.coverage90 = mean(c.inside90);
  f.coverage95 = mean(c.inside95);
  f.pit_histogram.assign(kPitBins, 0);
  for (double u : c.pit) {
    const int bin = std::clamp(static_cast<int>(u * kPitBins), 0, kPitBins - 1);
    ++f.pit_histogram[static_cast<std::size_t>(bin)];
  }
  return f;
}

nlohmann::json to_json(const std::string& target, const CalibrationFigures& f) {
  const auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; };
  return {
      {"target", target},
      {"flights", f.flights},
      {"median_ratio", number(f.median_ratio)},
      {"coverage",
       {{"50", number(f.coverage50)}, {"90", number(f.coverage90)}, {"95", number(f.coverage95)}}},
      {"pit_histogram", f.pit_histogram}};
}

std::string text_row(const std::string& target, const CalibrationFigures& f) {
  // The histogram as one digit per bin: 5 at a flat histogram's share, each digit a fifth of
  // it, "+" at twice or more.
  std::string bars;
  for (int count : f.pit_histogram) {
    const double fair = f.flights > 0 ? static_cast<double>(f.flights) / kPitBins : 1.0;
    const double share = count / fair;
    bars += share >= 2.0 ? '+' : static_cast<char>('0' + std::min(9, static_cast<int>(share * 5)));
  }
  char line[256];
  std::snprintf(line, sizeof line, "  %-10s %5d  %6.3f   %5.1f %5.1f %5.1f   |%s|", target.c_str(),
                f.flights, f.median_ratio, 100.0 * f.coverage50, 100.0 * f.coverage90,
                100.0 * f.coverage95, bars.c_str());
  return line;
}

std::string pit_svg(const std::string& title, const std::vector<std::string>& targets,
                    const std::vector<CalibrationFigures>& figs) {
  constexpr int kPanelW = 180, kPanelH = 110, kColumns = 5, kTop = 30;
  const int rows = static_cast<int>((targets.size() + kColumns - 1) / kColumns);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kColumns * kPanelW
      << "\" height=\"" << kTop + rows * kPanelH << "\" font-family=\"sans-serif\" "
      << "font-size=\"11\">\n<text x=\"8\" y=\"18\" font-size=\"14\">" << title
      << " (PIT: flat at the dashed line when calibrated)</text>\n";
  for (std::size_t p = 0; p < targets.size(); ++p) {
    const CalibrationFigures& f = figs[p];
    const int x0 = static_cast<int>(p % kColumns) * kPanelW + 10;
    const int y0 = kTop + static_cast<int>(p / kColumns) * kPanelH;
    const int w = kPanelW - 20, h = kPanelH - 35;
    const double fair = f.flights > 0 ? static_cast<double>(f.flights) / kPitBins : 1.0;
    const double top = 3.0 * fair;  // the plot's height: three times a flat bin
    svg << "<text x=\"" << x0 << "\" y=\"" << y0 + 12 << "\">" << targets[p] << " (n=" << f.flights
        << ")</text>\n";
    for (int b = 0; b < kPitBins; ++b) {
      const double bar = std::min(1.0, f.pit_histogram[static_cast<std::size_t>(b)] / top) * h;
      svg << "<rect x=\"" << x0 + b * w / kPitBins << "\" y=\"" << y0 + 18 + h - bar
          << "\" width=\"" << w / kPitBins - 1 << "\" height=\"" << bar
          << "\" fill=\"#4a7ab5\"/>\n";
    }
    const double flat = y0 + 18 + h - h / 3.0;
    svg << "<line x1=\"" << x0 << "\" x2=\"" << x0 + w << "\" y1=\"" << flat << "\" y2=\"" << flat
        << "\" stroke=\"#c33\" stroke-dasharray=\"4 3\"/>\n"
        << "<line x1=\"" << x0 << "\" x2=\"" << x0 + w << "\" y1=\"" << y0 + 18 + h << "\" y2=\""
        << y0 + 18 + h << "\" stroke=\"#333\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace waverley::bench
