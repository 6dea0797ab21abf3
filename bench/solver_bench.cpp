// `waverley-bench solver`: the TOP solver on the Chao, Golden & Wasil (1996) instances (gap to
// the `reference` column of best_known.csv) and on the OP instances (Tsiligirides; Chao 64/66),
// where the reference is the exact optimum when the DP can prove it. Every answer is re-checked
// against the instance (CheckSolution) before it is counted.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_commands.hpp"
#include "waverley/solver/instance.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::bench {
namespace {

namespace fs = std::filesystem;

// ../shared next to the checkout this file was compiled from (CMake passes absolute paths).
std::string DefaultShared() {
  return (fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared").string();
}

struct SolverBenchArgs {
  std::string set = "all";  // 1..7, all, op, everything
  std::string filter;       // substring of instance names
  double time_limit = 2.0;
  int threads = 2;
  std::uint64_t seed = 1;
  std::string csv;
  std::string save_better;  // directory for solutions better than the reference
  std::string shared = DefaultShared();
  int exact_up_to = 18;  // OP: prove optima up to this many reachable customers
};

struct Entry {
  std::string name;
  std::string group;  // "1".."7", "op-tsiligirides", "op-chao"
  fs::path path;
  bool op = false;
  double reference = -1.0;  // < 0 unknown
};

std::vector<std::string> SplitCsv(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<Entry> ChaoEntries(const SolverBenchArgs& a) {
  const fs::path dir = fs::path(a.shared) / "benchmarks/top/chao";
  std::ifstream in(dir / "best_known.csv");
  if (!in) throw std::runtime_error("cannot read " + (dir / "best_known.csv").string());
  std::string line;
  std::getline(in, line);
  const auto header = SplitCsv(line);
  const auto col = std::find(header.begin(), header.end(), "reference") - header.begin();
  if (col >= static_cast<long>(header.size())) {
    throw std::runtime_error("best_known.csv: no 'reference' column");
  }
  std::vector<Entry> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = SplitCsv(line);
    if (f.size() != header.size()) throw std::runtime_error("best_known.csv: bad row " + line);
    Entry e;
    e.name = f[0];
    e.group = e.name.substr(1, e.name.find('.') - 1);
    e.path = dir / (e.name + ".txt");
    e.reference = std::stod(f[static_cast<size_t>(col)]);
    out.push_back(e);
  }
  return out;
}

std::vector<Entry> OpEntries(const SolverBenchArgs& a) {
  std::vector<Entry> out;
  for (const char* sub : {"tsiligirides", "chao"}) {
    const fs::path dir = fs::path(a.shared) / "benchmarks/op" / sub;
    if (!fs::exists(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(dir)) {
      if (f.path().extension() == ".txt") files.push_back(f.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
      Entry e;
      e.name = p.stem().string();
      e.group = std::string("op-") + sub;
      e.path = p;
      e.op = true;
      out.push_back(e);
    }
  }
  return out;
}

struct InstanceRow {
  Entry entry;
  double reward = 0.0;
  double gap = 0.0;  // percent, reference - reward over reference
  double seconds = 0.0;
  std::string status;
  bool has_reference = false;
};

std::string RoutesText(const solver::SolveResult& r) {
  std::ostringstream s;
  s << "[";
  for (size_t v = 0; v < r.routes.size(); ++v) {
    s << (v ? ", " : "") << "[";
    for (size_t k = 0; k < r.routes[v].nodes.size(); ++k) {
      s << (k ? ", " : "") << r.routes[v].nodes[k];
    }
    s << "]";
  }
  s << "]";
  return s.str();
}

void RunSolverBench(const SolverBenchArgs& a) {
  std::vector<Entry> entries;
  if (a.set != "op") {
    for (auto& e : ChaoEntries(a)) {
      if (a.set == "all" || a.set == "everything" || a.set == e.group) entries.push_back(e);
    }
  }
  if (a.set == "op" || a.set == "everything") {
    for (auto& e : OpEntries(a)) entries.push_back(e);
  }
  if (!a.filter.empty()) {
    std::erase_if(entries,
                  [&](const Entry& e) { return e.name.find(a.filter) == std::string::npos; });
  }
  if (entries.empty()) throw std::runtime_error("no instance selected");
  std::unique_ptr<std::ofstream> csv;
  if (!a.csv.empty()) {
    csv = std::make_unique<std::ofstream>(a.csv);
    *csv << "instance,set,n,m,tmax,reference,reward,gap_percent,seconds,status,iterations,routes\n";
  }
  std::printf("solver bench: %zu instances, %.3g s each, %d thread(s), seed %llu\n", entries.size(),
              a.time_limit, a.threads, static_cast<unsigned long long>(a.seed));
  std::vector<InstanceRow> rows;
  for (size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    std::ifstream in(e.path);
    solver::Problem p = e.op ? solver::ReadOrienteering(in) : solver::ReadChaoTop(in);
    solver::SolverOptions o;
    o.time_limit_seconds = a.time_limit;
    o.threads = a.threads;
    o.seed = a.seed;
    const auto t0 = std::chrono::steady_clock::now();
    solver::SolveResult r = solver::Solve(p, o);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string why;
    if (!solver::CheckSolution(p, r, &why)) {
      throw std::runtime_error(e.name + ": infeasible answer: " + why);
    }
    InstanceRow row;
    row.entry = e;
    row.reward = r.reward;
    row.seconds = wall;
    row.status = solver::StatusName(r.status);
    if (e.op && e.reference < 0.0) {
      try {
        row.entry.reference = solver::SolveExact(p, a.exact_up_to).reward;
      } catch (const std::invalid_argument&) {
      }
    }
    row.has_reference = row.entry.reference >= 0.0;
    if (row.has_reference && row.entry.reference > 0.0) {
      row.gap = 100.0 * (row.entry.reference - row.reward) / row.entry.reference;
    }
    if (row.has_reference && row.reward > row.entry.reference + 1e-9 && !a.save_better.empty()) {
      fs::create_directories(a.save_better);
      std::ofstream out(fs::path(a.save_better) / (e.name + ".json"));
      out << "{\"instance\": \"" << e.name << "\", \"reward\": " << r.reward
          << ", \"reference\": " << row.entry.reference << ", \"routes\": " << RoutesText(r)
          << "}\n";
    }
    std::printf("[%3zu/%zu] %-32s ref %7.6g  got %7.6g  gap %6.3f%%  %6.3f s  %s\n", k + 1,
                entries.size(), e.name.c_str(), row.entry.reference, row.reward, row.gap, wall,
                row.status.c_str());
    std::fflush(stdout);
    if (csv) {
      *csv << e.name << "," << e.group << "," << p.num_nodes << "," << p.vehicles.size() << ","
           << p.vehicles[0].budget << ","
           << (row.has_reference ? std::to_string(row.entry.reference) : std::string()) << ","
           << r.reward << "," << row.gap << "," << wall << "," << row.status << "," << r.iterations
           << ",\"" << RoutesText(r) << "\"\n";
      csv->flush();
    }
    rows.push_back(row);
  }
  std::map<std::string, std::vector<const InstanceRow*>> groups;
  for (const auto& row : rows) groups[row.entry.group].push_back(&row);
  groups["all"] = {};
  for (const auto& row : rows) groups["all"].push_back(&row);
  std::printf("\n%-16s %5s %9s %9s %8s %8s %9s %9s\n", "set", "count", "mean gap", "max gap",
              "matched", "beaten", "mean s", "max s");
  for (const auto& [name, list] : groups) {
    int with_ref = 0, matched = 0, beaten = 0;
    double sum_gap = 0.0, max_gap = 0.0, sum_s = 0.0, max_s = 0.0;
    for (const InstanceRow* row : list) {
      sum_s += row->seconds;
      max_s = std::max(max_s, row->seconds);
      if (!row->has_reference) continue;
      ++with_ref;
      sum_gap += row->gap;
      max_gap = std::max(max_gap, row->gap);
      if (row->reward >= row->entry.reference - 1e-9) ++matched;
      if (row->reward > row->entry.reference + 1e-9) ++beaten;
    }
    std::printf("%-16s %5zu %8.4f%% %8.3f%% %4d/%-4d %8d %9.3f %9.3f\n", name.c_str(), list.size(),
                with_ref ? sum_gap / with_ref : 0.0, max_gap, matched, with_ref, beaten,
                sum_s / static_cast<double>(list.size()), max_s);
  }
}

void AddSolverBench(CLI::App& app) {
  auto a = std::make_shared<SolverBenchArgs>();
  auto* cmd = app.add_subcommand("solver", "TOP solver on the Chao and OP benchmark instances");
  cmd->add_option("--set", a->set, "1..7, all (Chao), op, everything (default all)");
  cmd->add_option("--filter", a->filter, "only instances whose name contains this");
  cmd->add_option("--time-limit", a->time_limit, "seconds per instance (default 2)");
  cmd->add_option("--threads", a->threads, "solver threads (default 2)");
  cmd->add_option("--seed", a->seed, "seed (default 1)");
  cmd->add_option("--csv", a->csv, "write one row per instance here");
  cmd->add_option("--save-better", a->save_better,
                  "directory for solutions that beat the reference (JSON per instance)");
  cmd->add_option("--shared", a->shared, "the ../shared directory with benchmarks/");
  cmd->add_option("--exact-up-to", a->exact_up_to,
                  "OP: prove optima by DP up to this many reachable customers (default 18)");
  cmd->callback([a]() { RunSolverBench(*a); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("solver", AddSolverBench);

}  // namespace waverley::bench
