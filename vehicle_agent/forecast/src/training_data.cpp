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

std::vector<std::string> motion_inputs(bool wind) {
  std::vector<std::string> names = {"u", "v", "r", "sin_psi", "cos_psi", "tau_x", "tau_y", "tau_n"};
  if (wind) names.insert(names.end(), {"wind_u", "wind_v"});
  return names;
}
Eigen::Vector2d body_from_earth(const Eigen::Vector2d& earth, double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * earth.x() + s * earth.y(), -s * earth.x() + c * earth.y()};
}

std::vector<std::string> motion_outputs() { return {"u_next", "v_next", "r_next"}; }
std::vector<std::string> power_inputs(int thrusters) {
  std::vector<std::string> names = {"P"};
  for (int i = 0; i < thrusters; ++i) names.push_back("duty_" + std::to_string(i) + "_next");
  return names;
}
std::vector<std::string> power_outputs() { return {"P_next"}; }
std::vector<std::string> power_residual_inputs(int thrusters) {
  std::vector<std::string> names = power_inputs(thrusters);
  names.front() = "P_residual";
  return names;
}
std::vector<std::string> power_residual_outputs() { return {"P_residual_next"}; }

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

namespace {

// [y_k, d_{k+1}] -> y_{k+1} over the whole log, y the measured power less `reference` (none: 0).
TrainingPairs power_like_pairs(const LogTable& log, double step_s, const PhysicsPower* reference) {
  const std::vector<std::size_t> rows = rows_at_step(log, step_s);
  const std::vector<std::string> duties = log.names_with_prefix("duty_");
  const int thrusters = static_cast<int>(duties.size());
  TrainingPairs pairs;
  pairs.inputs = reference ? power_residual_inputs(thrusters) : power_inputs(thrusters);
  pairs.outputs = reference ? power_residual_outputs() : power_outputs();
  if (rows.size() < 2) return pairs;
  Eigen::MatrixXd y = columns_at(log, {"P"}, rows);
  const Eigen::MatrixXd d = columns_at(log, duties, rows);
  if (reference) {  // as the physics forecaster observes the log, step by step
    double peak_w = 0.0;
    for (Eigen::Index k = 0; k < y.cols(); ++k) {
      peak_w = std::max(peak_w, y(0, k) - reference->hotel_w);
      y(0, k) -=
          reference->hotel_w + held_thrust_power_w(reference->curve_power_w(d.col(k)), peak_w);
    }
  }
  const Eigen::Index n = y.cols() - 1;
  Sequence s;
  s.inputs.resize(static_cast<Eigen::Index>(pairs.inputs.size()), n);
  s.inputs.topRows(1) = y.leftCols(n);
  s.inputs.bottomRows(thrusters) = d.rightCols(n);
  s.targets = y.rightCols(n);
  pairs.sequences.push_back(std::move(s));
  return pairs;
}

}  // namespace

TrainingPairs power_pairs(const LogTable& log, double step_s) {
  return power_like_pairs(log, step_s, nullptr);
}

TrainingPairs power_residual_pairs(const LogTable& log, double step_s,
                                   const PhysicsPower& physics) {
  return power_like_pairs(log, step_s, &physics);
}

TrainingPairs motion_pairs(const LogTable& log, double step_s, bool wind) {
  if (wind && !(log.has("wind_x") && log.has("wind_y"))) {
    throw Error(ErrorCode::kInvalidField,
                "the log \"" + log.source() +
                    "\" has no wind columns (wind_x, wind_y): it was flown without an anemometer",
                "--logs");
  }
  const std::vector<std::size_t> rows = rows_at_step(log, step_s);
  const std::vector<std::string>& mode = log.text("mode");
  const std::vector<double>& psi = log.column("psi");
  const std::vector<double>* wind_x = wind ? &log.column("wind_x") : nullptr;
  const std::vector<double>* wind_y = wind ? &log.column("wind_y") : nullptr;
  TrainingPairs pairs;
  pairs.inputs = motion_inputs(wind);
  pairs.outputs = motion_outputs();
  const std::vector<std::string> state = {"u", "v", "r"};
  const std::vector<std::string> tau = {"tau_x", "tau_y", "tau_n"};
  const auto flush = [&](std::vector<std::size_t>& run) {
    if (run.size() >= 3) {  // two pairs at least
      const std::vector<std::size_t> now(run.begin(), run.end() - 1);
      const std::vector<std::size_t> next(run.begin() + 1, run.end());
      Sequence s;
      s.inputs.resize(static_cast<Eigen::Index>(pairs.inputs.size()),
                      static_cast<Eigen::Index>(now.size()));
      s.inputs.topRows(3) = columns_at(log, state, now);
      for (std::size_t k = 0; k < now.size(); ++k) {
        const auto col = static_cast<Eigen::Index>(k);
        const double c = std::cos(psi[now[k]]), sn = std::sin(psi[now[k]]);
        s.inputs(3, col) = sn;
        s.inputs(4, col) = c;
        if (wind) {
          s.inputs.block<2, 1>(8, col) =
              body_from_earth({(*wind_x)[now[k]], (*wind_y)[now[k]]}, psi[now[k]]);
        }
      }
      s.inputs.middleRows(5, 3) = columns_at(log, tau, now);
      s.targets = columns_at(log, state, next);
      pairs.sequences.push_back(std::move(s));
    }
    run.clear();
  };
  std::vector<std::size_t> run;
  for (std::size_t i : rows) {
    const bool wind_known = !wind || (std::isfinite((*wind_x)[i]) && std::isfinite((*wind_y)[i]));
    if (on_autopilot(mode[i]) && wind_known) {
      run.push_back(i);
    } else {
      flush(run);
    }
  }
  flush(run);
  return pairs;
}

}  // namespace waverley::forecast
