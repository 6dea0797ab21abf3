#include "waverley/core/svg.hpp"

#include <iomanip>

namespace waverley::core {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

Svg::Svg(int width, int height) {
  out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
       << "\" viewBox=\"0 0 " << width << ' ' << height
       << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

void Svg::text(double x, double y, const std::string& s, const char* anchor, int size) {
  out_ << "<text x=\"" << fixed(x, 1) << "\" y=\"" << fixed(y, 1) << "\" text-anchor=\"" << anchor
       << "\" font-size=\"" << size << "\">" << escape(s) << "</text>\n";
}

void Svg::line(double x1, double y1, double x2, double y2, const char* colour, double width) {
  out_ << "<line x1=\"" << fixed(x1, 1) << "\" y1=\"" << fixed(y1, 1) << "\" x2=\"" << fixed(x2, 1)
       << "\" y2=\"" << fixed(y2, 1) << "\" stroke=\"" << colour << "\" stroke-width=\"" << width
       << "\"/>\n";
}

void Svg::polyline(const std::vector<std::pair<double, double>>& points, const char* colour,
                   double width) {
  out_ << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width
       << "\" points=\"";
  for (const auto& [x, y] : points) out_ << fixed(x, 1) << ',' << fixed(y, 1) << ' ';
  out_ << "\"/>\n";
}

void Svg::rect(double x, double y, double w, double h, const char* colour) {
  out_ << "<rect x=\"" << fixed(x, 1) << "\" y=\"" << fixed(y, 1) << "\" width=\"" << fixed(w, 1)
       << "\" height=\"" << fixed(h, 1) << "\" fill=\"" << colour << "\"/>\n";
}

void Svg::circle(double x, double y, double r, const char* colour) {
  out_ << "<circle cx=\"" << fixed(x, 1) << "\" cy=\"" << fixed(y, 1) << "\" r=\"" << r
       << "\" fill=\"" << colour << "\"/>\n";
}

std::string Svg::finish() {
  out_ << "</svg>\n";
  return out_.str();
}

}  // namespace waverley::core
