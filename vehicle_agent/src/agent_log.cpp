#include "waverley/agent/agent_log.hpp"

#include "waverley/protocol/csv.hpp"
#include "waverley/protocol/error.hpp"

#include <cmath>
#include <filesystem>

namespace waverley::agent {
namespace {

std::ofstream open(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) {
    throw Error(ErrorCode::kInvalidField, "cannot write \"" + path.string() + "\"", "--log");
  }
  out.precision(10);
  return out;
}

void number(std::ostream& out, double value) {
  out << ',';
  if (std::isfinite(value)) out << value;
}

}  // namespace

AgentLog::AgentLog(const std::string& directory, int thrusters)
    : directory_(directory), thrusters_(thrusters) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) {
    throw Error(ErrorCode::kInvalidField,
                "cannot create the log directory \"" + directory + "\": " + ec.message(), "--log");
  }
  const std::filesystem::path dir(directory);
  csv_ = open(dir / "timeseries.csv");
  events_ = open(dir / "events.jsonl");
  plans_ = open(dir / "plans.jsonl");
  csv_ << "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n";
  for (int i = 0; i < thrusters_; ++i) csv_ << ",duty_" << i;
  csv_ << ",V,I,P,E,S_b,S_p,S_t,from_x,from_y,target_x,target_y,target_psi,wind_x,wind_y,mode,"
          "task\n";
}

void AgentLog::row(const LogRow& r) {
  csv_ << r.t_s;
  for (double value : {r.x, r.y, r.psi, r.u, r.v, r.r, r.tau_x, r.tau_y, r.tau_n}) {
    number(csv_, value);
  }
  for (int i = 0; i < thrusters_; ++i) {
    number(csv_,
           static_cast<std::size_t>(i) < r.duty.size() ? r.duty[static_cast<std::size_t>(i)] : 0.0);
  }
  for (double value :
       {r.voltage_v, r.current_a, r.power_w, r.energy_j, r.s_b, r.s_p, r.s_t, r.from_x, r.from_y,
        r.target_x, r.target_y, r.target_psi, r.wind_x, r.wind_y}) {
    number(csv_, value);
  }
  csv_ << ',' << r.mode << ',' << protocol::csv_field(r.task) << '\n';
}

void AgentLog::event(const nlohmann::json& event) {
  events_ << event.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  csv_.flush();
}

void AgentLog::plan(double t_s, const nlohmann::json& document) {
  plans_ << nlohmann::json{{"t", t_s}, {"plan", document}}.dump(
                -1, ' ', false, nlohmann::json::error_handler_t::replace)
         << std::endl;
}

void AgentLog::summary(const nlohmann::json& summary) {
  std::ofstream out = open(std::filesystem::path(directory_) / "summary.json");
  out << summary.dump(2) << '\n';
  csv_.flush();
}

}  // namespace waverley::agent
