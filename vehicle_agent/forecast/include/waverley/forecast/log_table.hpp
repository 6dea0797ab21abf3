// An agent log (timeseries.csv, agent_log.hpp) read back into columns by name: what training
// and evaluation learn from, whether the log came from the simulated vessel or a real one.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace waverley::forecast {

class LogTable {
 public:
  // Throws waverley::Error naming the file (and line) for a file that cannot be read, a row
  // with the wrong number of fields, or a number that does not parse. Empty numeric fields
  // read as NaN (the log writes non-finite values that way).
  static LogTable read(const std::string& csv_path);

  const std::string& source() const { return source_; }
  std::size_t rows() const { return rows_; }
  bool has(std::string_view name) const;
  // A numeric column; throws waverley::Error naming the file and the column when absent.
  const std::vector<double>& column(std::string_view name) const;
  // A text column ("mode", "task").
  const std::vector<std::string>& text(std::string_view name) const;
  // The names of the columns that start with `prefix` ("duty_"), in file order.
  std::vector<std::string> names_with_prefix(std::string_view prefix) const;

 private:
  std::string source_;
  std::size_t rows_ = 0;
  std::vector<std::string> names_;
  std::vector<bool> numeric_;
  std::vector<std::vector<double>> numbers_;     // per column (empty for text columns)
  std::vector<std::vector<std::string>> texts_;  // per column (empty for numeric ones)
  std::size_t index_of(std::string_view name) const;
};

}  // namespace waverley::forecast
