#include "bench/validation/pseudo_reality.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "analysis/sim_real_checks.hpp"
#include "core/metrics.hpp"
#include "parsers/formats.hpp"
#include "parsers/load_inputs.hpp"
#include "sim/campaign.hpp"
#include "sim/instances.hpp"
#include "sim/random.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"

namespace preylab::bench {

namespace {

// Domain tags of the benchmark's own streams (instance subsets, lab seeds), apart from the
// simulator's.
constexpr std::uint64_t kSubsetDomain = 0x7375627365747321ULL;   // "subsets!"
constexpr std::uint64_t kLabSeedDomain = 0x6c61627365656421ULL;  // "labseed!"
constexpr std::uint64_t kSimSeedDomain = 0x73696d7365656421ULL;  // "simseed!"

PseudoCase make_case(std::string name, std::string description, sim::WorldParams lab,
                     Relabel relabel = Relabel::none) {
  return PseudoCase{std::move(name), std::move(description), lab, relabel, false};
}

const core::Instance& instance_of(const SimSide& sim, double probability, int replicate) {
  const std::string id = sim::instance_id(probability, replicate);
  for (const core::Instance& instance : sim.instances) {
    if (instance.id == id)
      return instance;
  }
  throw std::logic_error("no instance for replicate " + std::to_string(replicate));
}

// Runs f(i) for i in [0, count) on `threads` threads; each i writes only its own slot.
template <typename F>
void parallel_for(std::size_t count, int threads, F f) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1))
      f(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool)
    thread.join();
}

}  // namespace

std::vector<PseudoCase> standard_cases(const sim::WorldParams& world) {
  sim::WorldParams equal = world;
  equal.lost_record_probability = 0.0;
  equal.discard_run_probability = 0.0;
  std::vector<PseudoCase> cases;
  PseudoCase same = make_case("equal", "lab world = default world (independent noise)", equal);
  same.equal_world = true;
  cases.push_back(same);
  for (int percent : {10, 20, 30}) {
    sim::WorldParams slow = equal;
    slow.search_speed_cm_s *= 1.0 - percent / 100.0;
    slow.carry_speed_cm_s *= 1.0 - percent / 100.0;
    cases.push_back(make_case("slower-" + std::to_string(percent),
                              "search and carry speed -" + std::to_string(percent) + " %", slow));
  }
  // Worse prey sensing two ways: more missed readings (the sensor reads every control step, so
  // a miss is mostly made up at the next step) and a shorter sensor range.
  {
    sim::WorldParams sensing = equal;
    sensing.prey_sensor_miss = 0.60;
    cases.push_back(make_case("sensing-miss-0.6",
                              "prey sensor misses 0.6 of readings (default " +
                                  sim::format_number(world.prey_sensor_miss) + ")",
                              sensing));
  }
  {
    sim::WorldParams sensing = equal;
    sensing.prey_sensor_range_cm = world.prey_sensor_range_cm * 2.0 / 3.0;
    cases.push_back(
        make_case("sensing-range-" + sim::format_number(sensing.prey_sensor_range_cm),
                  "prey sensor range " + sim::format_number(sensing.prey_sensor_range_cm) +
                      " cm (default " + sim::format_number(world.prey_sensor_range_cm) + " cm)",
                  sensing));
  }
  for (double fraction : {0.75, 0.5}) {
    sim::WorldParams give_up = equal;
    give_up.search_timeout_s = world.search_timeout_s * fraction;
    cases.push_back(make_case("give-up-" + sim::format_number(give_up.search_timeout_s),
                              "search time limit " + sim::format_number(give_up.search_timeout_s) +
                                  " s (default " + sim::format_number(world.search_timeout_s) +
                                  " s)",
                              give_up));
  }
  for (double loss : {0.05, 0.15}) {
    sim::WorldParams lossy = equal;
    lossy.lost_record_probability = loss;
    cases.push_back(make_case("loss-" + sim::format_number(loss),
                              "RCX records lost with probability " + sim::format_number(loss),
                              lossy));
  }
  cases.push_back(
      make_case("swapped", "strategy labels rotated after emulation", equal, Relabel::cyclic));
  cases.push_back(make_case("reversed",
                            "best and worst strategy (sim mean efficiency) swapped per setup",
                            equal, Relabel::best_worst));
  return cases;
}

SimSide simulate_sim_side(const Design& design, const sim::WorldParams& world, int threads) {
  SimSide side;
  for (double p : design.prey_probabilities) {
    for (int k = 0; k < design.sim_runs; ++k) {
      core::Instance instance =
          sim::generate_instance(p, k, design.sim_seed, design.duration_ms, world);
      sim::finalize_instance(instance, world);
      side.instances.push_back(std::move(instance));
    }
  }
  std::vector<sim::CampaignTask> tasks;
  for (double p : design.prey_probabilities) {
    for (int k = 0; k < design.sim_runs; ++k) {
      for (const auto& strategy : design.strategies)
        tasks.push_back(sim::CampaignTask{core::Setup{design.colony_size, p}, strategy, k});
    }
  }
  side.runs.resize(tasks.size());
  parallel_for(tasks.size(), threads, [&](std::size_t i) {
    const sim::CampaignTask& task = tasks[i];
    const sim::RunSpec spec{task.setup,
                            sim::find_strategy(task.strategy),
                            &instance_of(side, task.setup.prey_probability, task.run_index),
                            sim::run_seed(design.sim_seed, task.setup, task.run_index),
                            task.run_index,
                            design.duration_ms,
                            false};
    core::Run run = sim::simulate_run(spec, world);
    run.id = core::run_key(run);
    side.runs[i] = std::move(run);
  });
  return side;
}

SimulatedSession simulate_session(const Design& design, const SimSide& sim,
                                  const sim::WorldParams& lab, const std::vector<int>& replicates,
                                  std::uint64_t lab_seed) {
  SimulatedSession session{lab, lab_seed, {}};
  for (double p : design.prey_probabilities) {
    const core::Setup setup{design.colony_size, p};
    for (int k : replicates) {
      for (const auto& strategy : design.strategies) {
        session.runs.push_back(sim::emulate_lab_run(sim::CampaignTask{setup, strategy, k},
                                                    instance_of(sim, p, k), design.duration_ms, lab,
                                                    lab_seed));
      }
    }
  }
  return session;
}

bool same_simulated_world(const sim::WorldParams& a, const sim::WorldParams& b) {
  for (const sim::ParameterInfo& info : sim::parameter_table()) {
    if (info.field != &sim::WorldParams::lost_record_probability && a.*info.field != b.*info.field)
      return false;
  }
  return true;
}

std::vector<core::Run> emulate_session(const Design& design, const SimSide& sim,
                                       const PseudoCase& pseudo, const std::vector<int>& replicates,
                                       std::uint64_t lab_seed) {
  return import_session(design, sim,
                        simulate_session(design, sim, pseudo.lab, replicates, lab_seed), pseudo);
}

std::vector<core::Run> import_session(const Design& design, const SimSide& sim,
                                      const SimulatedSession& simulated, const PseudoCase& pseudo) {
  if (!same_simulated_world(simulated.lab, pseudo.lab))
    throw std::invalid_argument("the case's lab world was not simulated in this session");
  const bool redo_downloads =
      simulated.lab.lost_record_probability != pseudo.lab.lost_record_probability;
  parsers::LabSession session;
  session.date = "2000-01-01";
  session.operator_name = "preylab-sim lab profile";
  session.emulated = true;
  std::vector<core::Run> runs;
  for (const sim::EmulatedRun& emulated : simulated.runs) {
    const core::Instance& instance = instance_of(sim, emulated.entry.setup.prey_probability,
                                                 emulated.entry.run_index.value_or(0));
    std::vector<parsers::RcxDownload> downloads = emulated.downloads;
    if (redo_downloads) {
      // world_run is already cut at a halt, so the whole duration keeps every remaining event.
      downloads = sim::emulate_downloads(emulated.world_run, design.duration_ms,
                                         pseudo.lab.lost_record_probability,
                                         sim::lab_run_seed(simulated.lab_seed, emulated.entry.setup,
                                                           emulated.entry.run_index.value_or(0)));
    }
    // Through the RCX format and back, as an import reads the downloads.
    std::vector<parsers::RcxDownload> parsed_downloads;
    for (std::size_t r = 0; r < downloads.size(); ++r) {
      std::ostringstream text;
      parsers::write_rcx(text, downloads[r]);
      std::istringstream in(text.str());
      auto parsed = parsers::parse_rcx(in, emulated.entry.robots[r].file);
      if (!parsed.ok())
        throw std::runtime_error("emulated RCX download does not parse");
      parsed_downloads.push_back(std::move(*parsed));
    }
    auto assembled = parsers::assemble_lab_run(session, emulated.entry, instance, parsed_downloads,
                                               "session.toml");
    if (!assembled.ok())
      throw std::runtime_error("emulated lab run does not assemble");
    if (assembled->status == core::RunStatus::valid)
      runs.push_back(std::move(*assembled));
  }
  if (pseudo.relabel == Relabel::none)
    return runs;
  std::map<std::string, std::map<core::StrategyId, core::StrategyId>> relabel;  // setup -> map
  for (double p : design.prey_probabilities) {
    const core::Setup setup{design.colony_size, p};
    auto& map = relabel[setup.key()];
    const auto& s = design.strategies;
    if (pseudo.relabel == Relabel::cyclic) {
      for (std::size_t i = 0; i < s.size(); ++i)
        map[s[i]] = s[(i + 1) % s.size()];
    } else {
      std::map<core::StrategyId, std::pair<double, int>> efficiency;  // sum, count
      for (const core::Run& run : sim.runs) {
        if (run.setup != setup)
          continue;
        const core::RunMetrics m =
            core::compute_run_metrics(run, instance_of(sim, p, run.run_index.value_or(0)));
        if (std::isfinite(m.efficiency_prey_per_duty_h)) {
          efficiency[run.strategy].first += m.efficiency_prey_per_duty_h;
          efficiency[run.strategy].second += 1;
        }
      }
      core::StrategyId best = s.front(), worst = s.front();
      const auto mean = [&](const core::StrategyId& id) {
        return efficiency[id].first / std::max(1, efficiency[id].second);
      };
      for (const auto& id : s) {
        if (mean(id) > mean(best))
          best = id;
        if (mean(id) < mean(worst))
          worst = id;
      }
      for (const auto& id : s)
        map[id] = id;
      map[best] = worst;
      map[worst] = best;
    }
  }
  for (core::Run& run : runs) {
    run.strategy = relabel.at(run.setup.key()).at(run.strategy);
    run.id = core::run_key(run);
  }
  return runs;
}

std::vector<int> session_replicates(std::uint64_t bench_seed, int r, int sim_runs, int count) {
  std::vector<int> all(static_cast<std::size_t>(sim_runs));
  std::iota(all.begin(), all.end(), 0);
  sim::RandomStream rng(
      sim::derive_key(sim::derive_key(bench_seed, kSubsetDomain), static_cast<std::uint64_t>(r)));
  // Fisher–Yates with the simulator's portable stream (std::shuffle is not specified
  // bit-for-bit across standard libraries).
  for (std::size_t i = all.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
    std::swap(all[i - 1], all[std::min(j, i - 1)]);
  }
  all.resize(static_cast<std::size_t>(std::min(count, sim_runs)));
  return all;
}

std::uint64_t replicate_lab_seed(std::uint64_t bench_seed, int r) {
  return sim::derive_key(sim::derive_key(bench_seed, kLabSeedDomain),
                         static_cast<std::uint64_t>(r));
}

std::vector<core::Run> first_replicates(const std::vector<core::Run>& runs,
                                        const std::vector<int>& replicates, int n) {
  const auto end = replicates.begin() + std::min<std::ptrdiff_t>(n, std::ssize(replicates));
  std::vector<core::Run> out;
  for (const core::Run& run : runs) {
    if (run.run_index && std::find(replicates.begin(), end, *run.run_index) != end)
      out.push_back(run);
  }
  return out;
}

Shift measure_shift(const SimSide& sim, const std::vector<core::Run>& real) {
  struct Cell {
    int sim_captured = 0, sim_appeared = 0, real_captured = 0, real_appeared = 0;
    double sim_efficiency = 0.0, real_efficiency = 0.0;
    int sim_n = 0, real_n = 0;
  };
  std::map<std::string, Cell> cells;  // setup/strategy
  std::map<std::string, const core::Instance*> instances;
  for (const core::Instance& instance : sim.instances)
    instances[instance.id] = &instance;
  // Sim runs on the instances the real runs use (matched, as validate's discrepancy is).
  std::map<std::string, bool> used;  // setup|strategy|instance
  for (const core::Run& run : real)
    used[run.setup.key() + "|" + run.strategy + "|" + run.instance_id] = true;
  const auto add = [&](const core::Run& run, bool is_real) {
    const core::RunMetrics m = core::compute_run_metrics(run, *instances.at(run.instance_id));
    Cell& cell = cells[run.setup.key() + "/" + run.strategy];
    (is_real ? cell.real_captured : cell.sim_captured) += m.retrieved_prey;
    (is_real ? cell.real_appeared : cell.sim_appeared) += m.appeared_prey;
    if (std::isfinite(m.efficiency_prey_per_duty_h)) {
      (is_real ? cell.real_efficiency : cell.sim_efficiency) += m.efficiency_prey_per_duty_h;
      (is_real ? cell.real_n : cell.sim_n) += 1;
    }
  };
  for (const core::Run& run : sim.runs) {
    if (used.count(run.setup.key() + "|" + run.strategy + "|" + run.instance_id) > 0)
      add(run, false);
  }
  for (const core::Run& run : real)
    add(run, true);
  Shift shift;
  int n = 0;
  for (const auto& [key, cell] : cells) {
    if (cell.sim_appeared == 0 || cell.real_appeared == 0 || cell.sim_n == 0 || cell.real_n == 0)
      continue;
    const double capture = 100.0 * cell.real_captured / cell.real_appeared -
                           100.0 * cell.sim_captured / cell.sim_appeared;
    const double efficiency =
        100.0 * ((cell.real_efficiency / cell.real_n) / (cell.sim_efficiency / cell.sim_n) - 1.0);
    shift.capture_pp += capture;
    shift.efficiency_percent += efficiency;
    shift.max_abs_capture_pp = std::max(shift.max_abs_capture_pp, std::fabs(capture));
    shift.max_abs_efficiency_percent =
        std::max(shift.max_abs_efficiency_percent, std::fabs(efficiency));
    ++n;
  }
  if (n > 0) {
    shift.capture_pp /= n;
    shift.efficiency_percent /= n;
  }
  return shift;
}

analysis::Verdict overall_verdict(const SimSide& sim, const std::vector<core::Run>& real,
                                  const analysis::ValidationOptions& options) {
  std::vector<core::Run> runs = sim.runs;
  runs.insert(runs.end(), real.begin(), real.end());
  const analysis::StudyData data = analysis::gather(runs, sim.instances);
  const analysis::ValidationResult result = analysis::validate(data, options);
  for (const analysis::ScopeVerdict& verdict : result.verdicts) {
    if (verdict.scope == "overall")
      return verdict.verdict;
  }
  throw std::logic_error("validate gave no overall verdict");
}

std::uint64_t campaign_sim_seed(std::uint64_t bench_seed, int campaign) {
  return sim::derive_key(sim::derive_key(bench_seed, kSimSeedDomain),
                         static_cast<std::uint64_t>(campaign));
}

std::uint64_t session_lab_seed(std::uint64_t bench_seed, int campaign, int session) {
  return sim::derive_key(replicate_lab_seed(bench_seed, campaign),
                         static_cast<std::uint64_t>(session));
}

std::vector<int> campaign_session_replicates(std::uint64_t bench_seed, int campaign, int sim_runs,
                                             int session, int session_runs) {
  const std::vector<int> order = session_replicates(bench_seed, campaign, sim_runs, sim_runs);
  const auto begin = static_cast<std::size_t>(session) * static_cast<std::size_t>(session_runs);
  const auto end = begin + static_cast<std::size_t>(session_runs);
  if (session < 0 || session_runs < 0 || end > order.size())
    throw std::invalid_argument("session " + std::to_string(session) + " of " +
                                std::to_string(session_runs) + " runs needs more than " +
                                std::to_string(sim_runs) + " instances");
  return {order.begin() + static_cast<std::ptrdiff_t>(begin),
          order.begin() + static_cast<std::ptrdiff_t>(end)};
}

void run_workers(int threads, const std::function<void()>& worker) {
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t)
    pool.emplace_back(worker);
  for (std::thread& thread : pool)
    thread.join();
}

void write_text_or_stdout(const std::string& file, const std::string& text) {
  if (file.empty()) {
    std::cout << text;
  } else {
    std::ofstream out(file);
    out << text;
  }
}

std::optional<sim::WorldParams> load_world(const std::string& params_file) {
  const auto loaded = sim::load_params_toml(params_file);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors())
      std::cerr << e.to_string() << '\n';
    return std::nullopt;
  }
  return loaded.value().params;
}

analysis::StudyData gather_sessions(const SimSide& sim,
                                    const std::vector<std::vector<core::Run>>& sessions,
                                    std::size_t count, const StudyAdjust& adjust) {
  std::vector<core::Run> runs = sim.runs;
  for (std::size_t s = 0; s < std::min(count, sessions.size()); ++s)
    runs.insert(runs.end(), sessions[s].begin(), sessions[s].end());
  analysis::StudyData data = analysis::gather(runs, sim.instances);
  if (adjust)
    adjust(data);
  return data;
}

void shift_level(analysis::StudyData& data, const core::StrategyId& strategy, double margins,
                 const std::map<std::string, int>& position_of_instance) {
  for (const core::Setup& setup : data.setups) {
    double shift[2] = {0.0, 0.0};  // efficiency, captured prey
    int m = 0;
    for (analysis::Metric metric : analysis::kMetrics) {
      double sum = 0.0;
      int n = 0;
      for (const analysis::RunRecord& run : data.runs) {
        if (run.source != core::RunSource::sim || run.setup != setup || run.strategy != strategy)
          continue;
        const double v = analysis::metric_value(run, metric);
        if (std::isfinite(v)) {
          sum += v;
          ++n;
        }
      }
      const analysis::Margin rule = analysis::default_margin(metric);
      const double margin =
          n == 0 ? 0.0 : (rule.relative ? rule.value * std::fabs(sum / n) : rule.value);
      shift[m++] = margins * margin;
    }
    const auto rounded = [](double x) { return static_cast<int>(std::floor(x + 0.5)); };
    for (analysis::RunRecord& run : data.runs) {
      if (run.source != core::RunSource::real || run.setup != setup || run.strategy != strategy)
        continue;
      if (std::isfinite(run.metrics.efficiency_prey_per_duty_h))
        run.metrics.efficiency_prey_per_duty_h += shift[0];
      const int i = position_of_instance.at(run.instance_id);
      run.metrics.retrieved_prey += rounded((i + 1) * shift[1]) - rounded(i * shift[1]);
    }
  }
}

void record_look(core::ValidationLedger& ledger, const analysis::AnytimeResult& result) {
  if (!result.new_look)
    return;
  core::ValidationLookRecord look = *result.new_look;
  look.recorded_at = kLookRecordedAt;
  ledger.looks.push_back(std::move(look));
  ledger.margins.insert(ledger.margins.end(), result.new_margins.begin(), result.new_margins.end());
  std::stable_sort(ledger.margins.begin(), ledger.margins.end(),
                   [](const auto& x, const auto& y) { return x.member < y.member; });
}

AnytimeCampaign validate_after_each_session(const SimSide& sim,
                                            const std::vector<std::vector<core::Run>>& sessions,
                                            const analysis::AnytimeOptions& options,
                                            const StudyAdjust& adjust) {
  AnytimeCampaign campaign;
  analysis::AnytimeOptions look_options = options;
  look_options.recorded_at = kLookRecordedAt;
  for (std::size_t s = 0; s < sessions.size(); ++s) {
    const analysis::StudyData data = gather_sessions(sim, sessions, s + 1, adjust);
    campaign.last = analysis::validate_anytime(data, campaign.ledger, look_options);
    record_look(campaign.ledger, campaign.last);
    AnytimeLook look;
    look.sessions = static_cast<int>(s) + 1;
    look.look = campaign.ledger.looks.empty() ? 0 : campaign.ledger.looks.back().look;
    const auto& outcomes = campaign.last.outcomes;
    if (!outcomes.empty())
      look.verdict = outcomes.back().verdict;
    for (std::size_t i = 0; i < campaign.last.scopes.size() && i < outcomes.size(); ++i)
      look.scope_verdicts.emplace_back(campaign.last.scopes[i], outcomes[i].verdict);
    campaign.looks.push_back(std::move(look));
  }
  return campaign;
}

}  // namespace preylab::bench
