// Self-contained SVG text for the reports' plots (campaigns, forecast evaluation): a white
// canvas, text, lines, polylines, rectangles and circles, coordinates to 0.1 px.
#pragma once

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace waverley::core {

// `x` with `digits` decimals (fixed notation).
std::string fixed(double x, int digits);

class Svg {
 public:
  Svg(int width, int height);
  void text(double x, double y, const std::string& s, const char* anchor = "start", int size = 11);
  void line(double x1, double y1, double x2, double y2, const char* colour, double width = 1.0);
  void polyline(const std::vector<std::pair<double, double>>& points, const char* colour,
                double width = 1.5);
  void rect(double x, double y, double w, double h, const char* colour);
  void circle(double x, double y, double r, const char* colour);
  std::string finish();

 private:
  std::ostringstream out_;
};

}  // namespace waverley::core
