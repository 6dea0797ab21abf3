#include "waverley/forecast/log_table.hpp"

#include "waverley/protocol/csv.hpp"
#include "waverley/protocol/error.hpp"

#include <charconv>
#include <fstream>
#include <limits>

namespace waverley::forecast {
namespace {

// The text columns agent_log.cpp writes; every other column is a number.
bool is_text_column(std::string_view name) { return name == "mode" || name == "task"; }

}  // namespace

LogTable LogTable::read(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot read the log \"" + csv_path + "\"");
  LogTable table;
  table.source_ = csv_path;
  std::string line;
  if (!std::getline(in, line)) {
    throw Error(ErrorCode::kParseError, "the log \"" + csv_path + "\" has no header line");
  }
  table.names_ = protocol::split_csv_line(line);
  const std::size_t width = table.names_.size();
  table.numbers_.resize(width);
  table.texts_.resize(width);
  for (const std::string& name : table.names_) table.numeric_.push_back(!is_text_column(name));
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> fields = protocol::split_csv_line(line);
    const auto where = [&] { return "\"" + csv_path + "\" line " + std::to_string(line_number); };
    if (fields.size() != width) {
      throw Error(ErrorCode::kParseError, where() + ": " + std::to_string(fields.size()) +
                                              " fields for " + std::to_string(width) + " columns");
    }
    for (std::size_t c = 0; c < width; ++c) {
      if (!table.numeric_[c]) {
        table.texts_[c].push_back(fields[c]);
        continue;
      }
      double value = std::numeric_limits<double>::quiet_NaN();
      const std::string& f = fields[c];
      if (!f.empty()) {
        const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
        if (ec != std::errc() || end != f.data() + f.size()) {
          throw Error(ErrorCode::kParseError,
                      where() + ": column " + table.names_[c] + " is not a number: " + f);
        }
      }
      table.numbers_[c].push_back(value);
    }
    ++table.rows_;
  }
  return table;
}

std::size_t LogTable::index_of(std::string_view name) const {
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (names_[c] == name) return c;
  }
  throw Error(ErrorCode::kMissingField,
              "the log \"" + source_ + "\" has no column " + std::string(name));
}

bool LogTable::has(std::string_view name) const {
  for (const std::string& n : names_) {
    if (n == name) return true;
  }
  return false;
}

const std::vector<double>& LogTable::column(std::string_view name) const {
  const std::size_t c = index_of(name);
  if (!numeric_[c]) {
    throw Error(ErrorCode::kInvalidField, "column " + std::string(name) + " is text");
  }
  return numbers_[c];
}

const std::vector<std::string>& LogTable::text(std::string_view name) const {
  const std::size_t c = index_of(name);
  if (numeric_[c]) {
    throw Error(ErrorCode::kInvalidField, "column " + std::string(name) + " is numeric");
  }
  return texts_[c];
}

std::vector<std::string> LogTable::names_with_prefix(std::string_view prefix) const {
  std::vector<std::string> out;
  for (const std::string& n : names_) {
    if (n.compare(0, prefix.size(), prefix) == 0) out.push_back(n);
  }
  return out;
}

}  // namespace waverley::forecast
