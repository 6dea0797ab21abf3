#include "waverley/forecast/training_data.hpp"

#include "waverley/protocol/error.hpp"

#include <cmath>
#include <sstream>

namespace waverley::forecast {
namespace {

// The activities flown on the autopilot (LOS guidance, AP azimuths), activity.cpp's names.
bool on_autopilot(const std::string& mode) {
  return mode == "transit" || mode == "returning_home" || mode == "goto";
}

std::string seconds(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

// The matrix of `names` (rows) at `rows` (columns).
Eigen::MatrixXd columns_at(const LogTable& log, const std::vector<std::string>& names,
                           const std::vector<std::size_t>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(names.size()),
                      static_cast<Eigen::Index>(rows.size()));
  for (std::size_t f = 0; f < names.size(); ++f) {
    const std::vector<double>& column = log.column(names[f]);
    for (std::size_t k = 0; k < rows.size(); ++k) out(f, k) = column[rows[k]];
  }
  return out;
}

}  // namespace

std::vector<std::string> motion_inputs() {
  return {"u", "v", "r", "sin_psi", "cos_psi", "tau_x", "tau_y", "tau_n"};
}
std::vector<std::string> motion_outputs() { return {"u_next", "v_next", "r_next"}; }
std::vector<std::string> power_inputs(int thrusters) {
  std::vector<std::string> names = {"P"};
  for (int i = 0; i < thrusters; ++i) names.push_back("duty_" + std::to_string(i) + "_next");
  return names;
}
std::vector<std::string> power_outputs() { return {"P_next"}; }

std::vector<std::size_t> rows_at_step(const LogTable& log, double step_s) {
  const std::vector<double>& t = log.column("t");
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && t[i] - t[i - 1] > 1.5 * step_s) {
      throw Error(ErrorCode::kInvalidField,
                  "the log \"" + log.source() + "\" has rows " + seconds(t[i] - t[i - 1]) +
                      " apart, coarser than the model's step of " + seconds(step_s) +
                      " (log every tick, or at the step)");
    }
    // Kept when a step has passed since the last kept row (with slack for float times).
    if (rows.empty() || t[i] - t[rows.back()] >= step_s - 1e-6) rows.push_back(i);
  }
  return rows;
}

TrainingPairs power_pairs(const LogTable& log, double step_s) {
  const std::vector<std::size_t> rows = rows_at_step(log, step_s);
  const std::vector<std::string> duties = log.names_with_prefix("duty_");
  TrainingPairs pairs;
  pairs.inputs = power_inputs(static_cast<int>(duties.size()));
  pairs.outputs = power_outputs();
  if (rows.size() < 2) return pairs;
  const std::vector<std::size_t> now(rows.begin(), rows.end() - 1);
  const std::vector<std::size_t> next(rows.begin() + 1, rows.end());
  Sequence s;
  s.inputs.resize(static_cast<Eigen::Index>(pairs.inputs.size()),
                  static_cast<Eigen::Index>(now.size()));
  s.inputs.topRows(1) = columns_at(log, {"P"}, now);
  s.inputs.bottomRows(static_cast<Eigen::Index>(duties.size())) = columns_at(log, duties, next);
  s.targets = columns_at(log, {"P"}, next);
  pairs.sequences.push_back(std::move(s));
  return pairs;
}

TrainingPairs motion_pairs(const LogTable& log, double step_s) {
  const std::vector<std::size_t> rows = rows_at_step(log, step_s);
  const std::vector<std::string>& mode = log.text("mode");
  const std::vector<double>& psi = log.column("psi");
  TrainingPairs pairs;
  pairs.inputs = motion_inputs();
  pairs.outputs = motion_outputs();
  const std::vector<std::string> state = {"u", "v", "r"};
  const std::vector<std::string> tau = {"tau_x", "tau_y", "tau_n"};
  const auto flush = [&](std::vector<std::size_t>& run) {
    if (run.size() >= 3) {  // two pairs at least
      const std::vector<std::size_t> now(run.begin(), run.end() - 1);
      const std::vector<std::size_t> next(run.begin() + 1, run.end());
      Sequence s;
      s.inputs.resize(8, static_cast<Eigen::Index>(now.size()));
      s.inputs.topRows(3) = columns_at(log, state, now);
      for (std::size_t k = 0; k < now.size(); ++k) {
        s.inputs(3, static_cast<Eigen::Index>(k)) = std::sin(psi[now[k]]);
        s.inputs(4, static_cast<Eigen::Index>(k)) = std::cos(psi[now[k]]);
      }
      s.inputs.bottomRows(3) = columns_at(log, tau, now);
      s.targets = columns_at(log, state, next);
      pairs.sequences.push_back(std::move(s));
    }
    run.clear();
  };
  std::vector<std::size_t> run;
  for (std::size_t i : rows) {
    if (on_autopilot(mode[i])) {
      run.push_back(i);
    } else {
      flush(run);
    }
  }
  flush(run);
  return pairs;
}

}  // namespace waverley::forecast
