// The validator's false-alarm rate and power (issue 9, item 4): pseudo-realities built from the
// default world, each validated against the same sim campaign as `preylab validate` does, the
// overall verdict counted per case and N over replicates with independent lab seeds.
// Table and command: docs/benchmarks.md, "Validator: false alarms and power".
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include "bench/validation/pseudo_reality.hpp"
#include "sim/params.hpp"

namespace {

using namespace preylab;

std::vector<int> parse_ints(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(std::stoi(item));
  return out;
}

std::string percent(int count, int total) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f %%", total > 0 ? 100.0 * count / total : 0.0);
  return text;
}

std::string fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.*f", digits, value);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Validator false-alarm rate and power on pseudo-realities of the default world"};
  std::string params_file = std::string(PREYLAB_SOURCE_DIR) + "/sim/params/default.toml";
  int replicates = 20;
  int threads = 2;
  int sim_runs = 40;
  std::uint64_t sim_seed = 1;
  std::uint64_t bench_seed = 9;
  std::string ns_text = "5,10,20";
  std::string only;
  std::string csv_file, table_file;
  analysis::ValidationOptions options;  // the `preylab validate` defaults unless changed
  options.analysis.seed = 1;            // validate --seed default
  options.analysis.resamples = 100000;  // validate --resamples default
  app.add_option("--params", params_file, "Default world TOML (read at run time)");
  app.add_option("--replicates", replicates, "Lab sessions per case (independent lab seeds)");
  app.add_option("--threads", threads, "Worker threads (results do not depend on it)");
  app.add_option("--sim-runs", sim_runs, "Sim runs per cell, on instances 0..n-1");
  app.add_option("--sim-seed", sim_seed, "Campaign seed of the instances and sim runs");
  app.add_option("--bench-seed", bench_seed, "Seed of the lab seeds and instance subsets");
  app.add_option("--ns", ns_text, "Emulated runs per cell, comma-separated");
  app.add_option("--cases", only, "Only these cases, comma-separated (default all)");
  app.add_option("--seed", options.analysis.seed, "validate --seed");
  app.add_option("--resamples", options.analysis.resamples, "validate --resamples");
  app.add_option("--exact-max-pairs", options.analysis.exact_max_pairs,
                 "AnalysisOptions::exact_max_pairs (exact sign-flip enumeration up to 2^n)");
  app.add_option("--power-replicates", options.power_replicates, "validate --power-replicates");
  app.add_option("--power-resamples", options.power_resamples,
                 "ValidationOptions::power_resamples");
  app.add_option("--bootstrap", options.bootstrap, "ValidationOptions::bootstrap");
  app.add_option("--histogram-permutations", options.histogram_permutations,
                 "ValidationOptions::histogram_permutations");
  app.add_option("--csv", csv_file, "Write one row per case, replicate and N here");
  app.add_option("--table", table_file, "Write the Markdown table here (default stdout)");
  CLI11_PARSE(app, argc, argv);

  const std::optional<sim::WorldParams> loaded = bench::load_world(params_file);
  if (!loaded)
    return 2;
  const sim::WorldParams world = *loaded;
  const std::vector<int> ns = parse_ints(ns_text);
  const int n_max = *std::max_element(ns.begin(), ns.end());
  std::vector<bench::PseudoCase> cases;
  for (const bench::PseudoCase& c : bench::standard_cases(world)) {
    if (only.empty() || ("," + only + ",").find("," + c.name + ",") != std::string::npos)
      cases.push_back(c);
  }

  bench::Design design;
  design.sim_runs = sim_runs;
  design.sim_seed = sim_seed;
  const auto start = std::chrono::steady_clock::now();
  const bench::SimSide sim = bench::simulate_sim_side(design, world, threads);
  std::cerr << "validation_bench: " << sim.runs.size() << " sim runs, " << cases.size()
            << " cases x " << replicates << " replicates x N = " << ns_text << '\n';

  struct Outcome {
    bench::Shift shift;                       // at the largest N
    std::vector<analysis::Verdict> verdicts;  // per N
  };
  // Cases whose lab worlds simulate alike share one simulation per replicate.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return bench::same_simulated_world(cases[g.front()].lab, cases[c].lab);
    });
    if (group == groups.end())
      groups.push_back({c});
    else
      group->push_back(c);
  }
  const auto reps = static_cast<std::size_t>(replicates);
  std::vector<Outcome> outcomes(cases.size() * reps);  // [case][replicate]
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  std::ofstream partial;
  if (!csv_file.empty())
    partial.open(csv_file + ".partial");
  const auto worker = [&] {
    for (std::size_t i = next.fetch_add(1); i < groups.size() * reps; i = next.fetch_add(1)) {
      const std::vector<std::size_t>& group = groups[i / reps];
      const int r = static_cast<int>(i % reps);
      const std::vector<int> subset = bench::session_replicates(bench_seed, r, sim_runs, n_max);
      const bench::SimulatedSession simulated = bench::simulate_session(
          design, sim, cases[group.front()].lab, subset, bench::replicate_lab_seed(bench_seed, r));
      for (std::size_t c : group) {
        const std::vector<core::Run> session =
            bench::import_session(design, sim, simulated, cases[c]);
        Outcome& outcome = outcomes[c * reps + static_cast<std::size_t>(r)];
        outcome.shift = bench::measure_shift(sim, session);
        for (int n : ns) {
          outcome.verdicts.push_back(
              bench::overall_verdict(sim, bench::first_replicates(session, subset, n), options));
        }
        const std::size_t finished = done.fetch_add(1) + 1;
        std::lock_guard<std::mutex> lock(print);
        for (std::size_t j = 0; j < ns.size() && partial; ++j) {
          partial << cases[c].name << ',' << r << ',' << ns[j] << ','
                  << analysis::to_string(outcome.verdicts[j]) << std::endl;
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cerr << "\r" << finished << "/" << outcomes.size() << " sessions, " << elapsed << " s"
                  << std::flush;
      }
    }
  };
  bench::run_workers(threads, worker);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "\nvalidation_bench: " << wall << " s wall\n";

  if (!csv_file.empty()) {
    std::ofstream csv(csv_file);
    csv << "case,replicate,lab_seed,n,verdict,capture_shift_pp,efficiency_shift_percent\n";
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const int r = static_cast<int>(i % static_cast<std::size_t>(replicates));
      for (std::size_t j = 0; j < ns.size(); ++j) {
        csv << cases[i / static_cast<std::size_t>(replicates)].name << ',' << r << ','
            << bench::replicate_lab_seed(bench_seed, r) << ',' << ns[j] << ','
            << analysis::to_string(outcomes[i].verdicts[j]) << ',' << outcomes[i].shift.capture_pp
            << ',' << outcomes[i].shift.efficiency_percent << '\n';
      }
    }
  }

  std::ostringstream table;
  table << "| case | what differs | capture Δ pp (largest cell) | efficiency Δ % (largest cell) |";
  for (int n : ns)
    table << " N = " << n << ": contradicted / not inv. / inconcl. |";
  table << "\n|---|---|---|---|";
  for (std::size_t j = 0; j < ns.size(); ++j)
    table << "---|";
  table << '\n';
  for (std::size_t c = 0; c < cases.size(); ++c) {
    bench::Shift mean;
    std::vector<std::map<analysis::Verdict, int>> counts(ns.size());
    for (int r = 0; r < replicates; ++r) {
      const Outcome& o =
          outcomes[c * static_cast<std::size_t>(replicates) + static_cast<std::size_t>(r)];
      mean.capture_pp += o.shift.capture_pp / replicates;
      mean.efficiency_percent += o.shift.efficiency_percent / replicates;
      mean.max_abs_capture_pp += o.shift.max_abs_capture_pp / replicates;
      mean.max_abs_efficiency_percent += o.shift.max_abs_efficiency_percent / replicates;
      for (std::size_t j = 0; j < ns.size(); ++j)
        ++counts[j][o.verdicts[j]];
    }
    table << "| " << cases[c].name << " | " << cases[c].description << " | "
          << fixed(mean.capture_pp, 1) << " (" << fixed(mean.max_abs_capture_pp, 1).substr(1)
          << ") | " << fixed(mean.efficiency_percent, 1) << " ("
          << fixed(mean.max_abs_efficiency_percent, 1).substr(1) << ") |";
    for (std::size_t j = 0; j < ns.size(); ++j) {
      table << ' ' << percent(counts[j][analysis::Verdict::contradicted], replicates) << " / "
            << percent(counts[j][analysis::Verdict::not_invalidated], replicates) << " / "
            << percent(counts[j][analysis::Verdict::inconclusive], replicates) << " |";
    }
    table << '\n';
  }
  bench::write_text_or_stdout(table_file, table.str());
  return 0;
}
