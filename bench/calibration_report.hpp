// The figures of `waverley-bench calibration`: how well a plan's predicted energy distribution
// (per task and for the route) covers what simulated flights then measure. A prediction is the
// plan's own: its flown scenarios in flight mode, a Gaussian of its mean and std otherwise.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace waverley::bench {

// A predictive distribution of one energy.
class Prediction {
 public:
  // From scenarios (empirical; non-finite values, unfinished flights, sort above every finite
  // one); a Gaussian(mean, std) when `scenarios` is empty.
  Prediction(double mean_j, double std_j, std::vector<double> scenarios_j);
  double mean_j() const { return mean_; }
  double cdf(double x) const;       // P(energy <= x)
  double quantile(double q) const;  // q in (0, 1)
  bool empirical() const { return !sorted_.empty(); }

 private:
  double mean_, std_;
  std::vector<double> sorted_;
};

// Measured values of one predicted energy (a task, all tasks, or the route) over the flights.
struct Calibration {
  std::vector<double> ratio;  // measured / predicted mean
  std::vector<double> pit;    // probability integral transform: the prediction's cdf(measured)
  std::vector<int> inside50, inside90, inside95;  // 1 when inside the central interval
  void add(const Prediction& p, double measured_j);
  void merge(const Calibration& other);
  int flights() const { return static_cast<int>(ratio.size()); }
};

constexpr int kPitBins = 10;

struct CalibrationFigures {
  int flights = 0;
  double median_ratio = 0.0;
  double coverage50 = 0.0, coverage90 = 0.0, coverage95 = 0.0;
  std::vector<int> pit_histogram;  // kPitBins counts
};
CalibrationFigures figures(const Calibration& c);
nlohmann::json to_json(const std::string& target, const CalibrationFigures& f);

// One line: target, flights, median ratio, coverages and the PIT histogram as a bar of digits.
std::string text_row(const std::string& target, const CalibrationFigures& f);
// An SVG of PIT histograms (one panel per target; a calibrated prediction is flat at the dashed
// line).
std::string pit_svg(const std::string& title, const std::vector<std::string>& targets,
                    const std::vector<CalibrationFigures>& figures);

}  // namespace waverley::bench
