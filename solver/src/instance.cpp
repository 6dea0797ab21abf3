#include "waverley/solver/instance.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace waverley::solver {
namespace {

[[noreturn]] void Fail(int line, const std::string& message) {
  throw std::invalid_argument("line " + std::to_string(line) + ": " + message);
}

// Next non-blank line; false at end of input.
bool NextLine(std::istream& in, std::string* line, int* number) {
  while (std::getline(in, *line)) {
    ++*number;
    if (!line->empty() && line->back() == '\r') line->pop_back();
    if (line->find_first_not_of(" \t") != std::string::npos) return true;
  }
  return false;
}

// Reads exactly `count` numbers from `line`; anything else on the line is an error.
std::vector<double> Numbers(const std::string& line, int number, int count, const char* what) {
  std::istringstream s(line);
  std::vector<double> out;
  std::string token;
  while (s >> token) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(value)) {
      Fail(number, std::string("expected ") + what + ", '" + token + "' is not a number");
    }
    out.push_back(value);
  }
  if (static_cast<int>(out.size()) != count) {
    Fail(number, std::string("expected ") + what + " (" + std::to_string(count) +
                     " numbers), got " + std::to_string(out.size()));
  }
  return out;
}

// A header line `key value`.
double Header(std::istream& in, int* number, const char* key) {
  std::string line;
  if (!NextLine(in, &line, number)) Fail(*number + 1, std::string("missing '") + key + " ...'");
  std::istringstream s(line);
  std::string word;
  s >> word;
  if (word != key) Fail(*number, std::string("expected '") + key + " <value>', got '" + line + "'");
  std::string rest;
  std::getline(s, rest);
  return Numbers(rest, *number, 1, (std::string("a value after '") + key + "'").c_str())[0];
}

int AsCount(double value, int line, const char* what, int minimum) {
  if (value != std::floor(value) || value < minimum || value > 1e6) {
    Fail(line, std::string(what) + " must be an integer >= " + std::to_string(minimum));
  }
  return static_cast<int>(value);
}

void ReadPoints(std::istream& in, int* number, int count, std::vector<double>* x,
                std::vector<double>* y, std::vector<double>* score) {
  std::string line;
  for (int k = 0; k < count; ++k) {
    if (!NextLine(in, &line, number)) {
      Fail(*number + 1, "expected point " + std::to_string(k + 1) + " of " + std::to_string(count) +
                            " ('x y score'), file ended");
    }
    auto v = Numbers(line, *number, 3, "'x y score'");
    if (v[2] < 0.0) Fail(*number, "score must be >= 0");
    x->push_back(v[0]);
    y->push_back(v[1]);
    score->push_back(v[2]);
  }
}

}  // namespace

Problem ReadChaoTop(std::istream& in) {
  int number = 0;
  const int n = AsCount(Header(in, &number, "n"), number, "n", 2);
  const int m = AsCount(Header(in, &number, "m"), number, "m", 1);
  const double tmax = Header(in, &number, "tmax");
  if (tmax < 0.0) Fail(number, "tmax must be >= 0");
  std::vector<double> x, y, score;
  ReadPoints(in, &number, n, &x, &y, &score);
  std::string line;
  if (NextLine(in, &line, &number))
    Fail(number, "unexpected data after the " + std::to_string(n) + " points");
  score.front() = 0.0;
  score.back() = 0.0;
  return MakeEuclideanProblem(x, y, score, m, tmax, 0, n - 1);
}

Problem ReadOrienteering(std::istream& in) {
  int number = 0;
  std::string line;
  if (!NextLine(in, &line, &number)) Fail(1, "expected 'Tmax P', file is empty");
  auto head = Numbers(line, number, 2, "'Tmax P'");
  if (head[0] < 0.0) Fail(number, "Tmax must be >= 0");
  const int paths = AsCount(head[1], number, "P", 1);
  std::vector<double> x, y, score;
  while (NextLine(in, &line, &number)) {
    auto v = Numbers(line, number, 3, "'x y score'");
    if (v[2] < 0.0) Fail(number, "score must be >= 0");
    x.push_back(v[0]);
    y.push_back(v[1]);
    score.push_back(v[2]);
  }
  if (x.size() < 2) Fail(number, "at least a start and an end point are needed");
  score[0] = 0.0;
  score[1] = 0.0;
  return MakeEuclideanProblem(x, y, score, paths, head[0], 0, 1);
}

}  // namespace waverley::solver
