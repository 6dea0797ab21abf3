// CSV as the agent's logs write it (RFC 4180): a field with a comma, quote or line break is
// quoted, quotes doubled. The writer (agent_log.cpp) and the readers of timeseries.csv
// (identification, the forecaster's training) share these two.
#pragma once

#include <string>
#include <vector>

namespace waverley::protocol {

// `text` as one CSV field, quoted when it has to be.
std::string csv_field(const std::string& text);
// One CSV line split into its fields, quoted fields unquoted; a trailing '\r' is dropped.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace waverley::protocol
