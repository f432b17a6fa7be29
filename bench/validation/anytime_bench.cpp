// The validator in the workflow users follow (issue 19, item 7): a look after every lab session.
// A campaign is its own sim campaign (40 sim runs per cell) and 8 lab sessions of 5 runs per cell
// on fresh instances; after each session the study is validated with the anytime design
// (analysis::validate_anytime with the ledger of the earlier looks) and the new look recorded, as
// `preylab validate` does. Worlds: the equal world, its runs with one level shifted by exactly
// one margin, a world inside the margins, worlds beyond them, and rotated strategy labels. Beside
// it, on the same campaigns, the fixed design at N = 20 and 40 (one look each).
// Table and command: docs/benchmarks.md, "Validator across lab sessions (anytime design)".
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>

#include "analysis/anytime_validation.hpp"
#include "analysis/fixed_design.hpp"
#include "analysis/verdict.hpp"
#include "bench/validation/pseudo_reality.hpp"
#include "sim/instances.hpp"
#include "sim/params.hpp"

namespace {

using namespace preylab;
using analysis::Verdict;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty())
      out.push_back(item);
  }
  return out;
}

std::vector<int> parse_ints(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : split(text))
    out.push_back(std::stoi(item));
  return out;
}

std::vector<double> parse_doubles(const std::string& text) {
  std::vector<double> out;
  for (const std::string& item : split(text))
    out.push_back(std::stod(item));
  return out;
}

std::string format(const char* spec, double value) {
  char text[64];
  std::snprintf(text, sizeof text, spec, value);
  return text;
}

std::string percent(int count, int total) {
  return total > 0 ? format("%.0f %%", 100.0 * count / total) : "–";
}

// Exact (Clopper–Pearson) two-sided 95 % interval of a binomial share, by bisection on the
// binomial tail (k successes of n).
double binomial_tail_at_least(int k, int n, double p) {  // P(X >= k)
  if (k <= 0)
    return 1.0;
  double sum = 0.0;
  for (int x = k; x <= n; ++x) {
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) +
                            x * std::log(p) + (n - x) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return sum;
}
std::pair<double, double> clopper_pearson(int k, int n) {
  const auto solve = [&](auto too_low) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = (lo + hi) / 2.0;
      (too_low(mid) ? lo : hi) = mid;
    }
    return (lo + hi) / 2.0;
  };
  const double low =
      k == 0 ? 0.0 : solve([&](double p) { return binomial_tail_at_least(k, n, p) < 0.025; });
  const double high =
      k == n ? 1.0
             : solve([&](double p) { return 1.0 - binomial_tail_at_least(k + 1, n, p) > 0.025; });
  return {low, high};
}
std::string share_with_interval(int count, int total) {
  if (total == 0)
    return "no campaign";
  const auto [low, high] = clopper_pearson(count, total);
  return std::to_string(count) + " of " + std::to_string(total) + " = " +
         format("%.1f %%", 100.0 * count / total) + " (95 % CI " + format("%.1f", 100.0 * low) +
         "–" + format("%.1f %%", 100.0 * high) + ")";
}

struct World {
  std::string name;
  std::string kind;  // equal, one margin, inside, beyond, rotated
  std::string description;
  bench::PseudoCase pseudo;
  bool shifted = false;  // one-margin: the equal world's runs with one level moved by a margin
  int campaigns = 0;
};

// One member (level or effect) of one campaign at the last look.
struct MemberStat {
  std::string key;
  std::string label;  // "4x0.01 labella efficiency", "4x0.01 alliance − li efficiency"
  std::string scope;
  bool effect = false;
  bool pooled = false;    // level of all strategies pooled
  bool opposite = false;  // effect shown of the opposite sign to sim's (by the last look)
  double estimate = 0.0, margin = 0.0;
  double sim_reference = 0.0;  // sim's mean (level) or sim's effect a − b (effect)
  double sigma_d = kNaN;       // sd of the member's unit differences at the last look (recomputed)
  bool inside = false, differs = false;
  int inside_n = 0, differs_n = 0, beyond_n = 0;  // lab runs per cell when it first held; 0: never
  [[nodiscard]] int flagged_n() const {
    if (differs_n == 0 || beyond_n == 0)
      return std::max(differs_n, beyond_n);
    return std::min(differs_n, beyond_n);
  }
};

struct Outcome {
  bool done = false;
  std::uint64_t sim_seed = 0;
  std::vector<int> ns;                      // lab runs per cell after each session
  std::vector<int> looks;                   // the ledger's look number after each session
  std::vector<Verdict> verdicts;            // overall, per session
  std::vector<std::string> scope_verdicts;  // per session: "4x0.005=...;4x0.01=...;all=..."
  std::vector<Verdict> fixed;               // per fixed N
  std::vector<MemberStat> members;          // levels and effects, in the design's member order
  int lab_runs = 0;                         // valid lab runs after the last session
};

// The unit differences of a member recomputed from the data: per matched cell (strategy,
// instance) the mean of its lab − sim pair differences; pooled level: per instance block with
// every strategy, the mean over strategies; effect a − b: per instance block with both, a's
// unit − b's. The units the anytime design forms when every lab run pairs with the one sim run
// of its cell and every session covers whole instance blocks.
std::vector<double> member_units(const analysis::StudyData& data,
                                 const std::vector<std::string>& setups,
                                 const analysis::MemberEvidence& member,
                                 const std::vector<core::StrategyId>& strategies) {
  const analysis::Metric metric = member.metric;
  // (setup, instance) -> strategy -> (lab values, sim values)
  std::map<std::pair<std::string, std::string>,
           std::map<core::StrategyId, std::pair<std::vector<double>, std::vector<double>>>>
      blocks;
  for (const analysis::RunRecord& run : data.runs) {
    const std::string setup = run.setup.key();
    if (std::find(setups.begin(), setups.end(), setup) == setups.end())
      continue;
    const double v = analysis::metric_value(run, metric);
    if (!std::isfinite(v))
      continue;
    auto& cell = blocks[{setup, run.instance_id}][run.strategy];
    (run.source == core::RunSource::real ? cell.first : cell.second).push_back(v);
  }
  const auto unit_of = [](const std::pair<std::vector<double>, std::vector<double>>& cell) {
    double sum = 0.0;
    for (double lab : cell.first) {
      for (double sim : cell.second)
        sum += lab - sim;
    }
    return sum / static_cast<double>(cell.first.size() * cell.second.size());
  };
  const auto unit = [&](const auto& block, const core::StrategyId& s) -> std::optional<double> {
    const auto it = block.find(s);
    if (it == block.end() || it->second.first.empty() || it->second.second.empty())
      return std::nullopt;
    return unit_of(it->second);
  };
  std::vector<double> out;
  for (const auto& [key, block] : blocks) {
    if (member.kind == analysis::MemberKind::effect) {
      const auto a = unit(block, member.a), b = unit(block, member.b);
      if (a && b)
        out.push_back(*a - *b);
      continue;
    }
    if (member.strategy) {
      if (const auto u = unit(block, *member.strategy))
        out.push_back(*u);
      continue;
    }
    double sum = 0.0;
    bool complete = true;
    for (const core::StrategyId& s : strategies) {
      const auto it = block.find(s);
      if (it == block.end() || it->second.first.empty() || it->second.second.empty()) {
        complete = false;
        break;
      }
      sum += unit_of(it->second);
    }
    if (complete)
      out.push_back(sum / static_cast<double>(strategies.size()));
  }
  return out;
}

double sample_sd(const std::vector<double>& x) {
  if (x.size() < 2)
    return kNaN;
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x)
    ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

// The fixed design's overall verdict on `data`: fixed_design_members, decide_verdict per scope,
// overall_verdict (the default margins).
Verdict fixed_verdict(const analysis::StudyData& data, int runs_per_cell) {
  const std::vector<analysis::Scope> scopes =
      analysis::validation_scopes(analysis::setups_of(data, core::RunSource::real));
  const std::vector<analysis::MemberEvidence> members =
      analysis::fixed_design_members(data, scopes, analysis::FixedMemberOptions{});
  std::vector<analysis::VerdictOutcome> outcomes;
  std::vector<std::string> names;
  for (const analysis::Scope& scope : scopes) {
    analysis::ScopeEvidence evidence;
    evidence.scope = scope.name;
    evidence.interval_name = "CI";
    evidence.runs_now = runs_per_cell;
    for (const analysis::MemberEvidence& m : members) {
      if (m.scope == scope.name)
        evidence.members.push_back(m);
    }
    outcomes.push_back(analysis::decide_verdict(evidence));
    names.push_back(scope.name);
  }
  return analysis::overall_verdict(outcomes, names).verdict;
}

struct Settings {
  sim::WorldParams world;  // the default world: the sim side
  bench::Design design;
  std::uint64_t bench_seed = 19;
  int sessions = 8;
  int session_runs = 5;
  std::vector<int> fixed_ns{20, 40};
  std::string shift_strategy = "labella";
  double shift_margins = 1.0;
};

// Everything of one campaign index: its sim side, the lab sessions of every world that has this
// many campaigns (worlds that simulate alike share the simulation), the looks and the fixed
// design. Writes only outcomes[w][campaign].
void run_campaign(const Settings& settings, const std::vector<World>& worlds, int campaign,
                  std::vector<std::vector<Outcome>>& outcomes) {
  bench::Design design = settings.design;
  design.sim_seed = bench::campaign_sim_seed(settings.bench_seed, campaign);
  const bench::SimSide sim = bench::simulate_sim_side(design, settings.world, 1);
  std::vector<std::vector<int>> replicates;  // per session
  std::map<std::string, int> position_of_instance;
  for (int s = 0; s < settings.sessions; ++s) {
    replicates.push_back(bench::campaign_session_replicates(
        settings.bench_seed, campaign, design.sim_runs, s, settings.session_runs));
    for (std::size_t j = 0; j < replicates.back().size(); ++j) {
      for (double p : design.prey_probabilities) {
        position_of_instance[sim::instance_id(p, replicates.back()[j])] =
            s * settings.session_runs + static_cast<int>(j);
      }
    }
  }
  // Worlds of this campaign, grouped by what they simulate.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    if (campaign >= worlds[w].campaigns)
      continue;
    auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return bench::same_simulated_world(worlds[g.front()].pseudo.lab, worlds[w].pseudo.lab);
    });
    if (group == groups.end())
      groups.push_back({w});
    else
      group->push_back(w);
  }
  analysis::AnytimeOptions options;  // `preylab validate`'s defaults
  options.forecast_replicates = 0;   // no "need ≈ n" forecast: it only costs time here
  for (const std::vector<std::size_t>& group : groups) {
    std::vector<bench::SimulatedSession> simulated;
    for (int s = 0; s < settings.sessions; ++s) {
      simulated.push_back(bench::simulate_session(
          design, sim, worlds[group.front()].pseudo.lab, replicates[static_cast<std::size_t>(s)],
          bench::session_lab_seed(settings.bench_seed, campaign, s)));
    }
    for (std::size_t w : group) {
      const World& world = worlds[w];
      std::vector<std::vector<core::Run>> sessions;
      for (const bench::SimulatedSession& session : simulated)
        sessions.push_back(bench::import_session(design, sim, session, world.pseudo));
      bench::StudyAdjust adjust;
      if (world.shifted) {
        adjust = [&](analysis::StudyData& data) {
          bench::shift_level(data, settings.shift_strategy, settings.shift_margins,
                             position_of_instance);
        };
      }
      Outcome& out = outcomes[w][static_cast<std::size_t>(campaign)];
      out.sim_seed = design.sim_seed;
      const bench::AnytimeCampaign looks =
          bench::validate_after_each_session(sim, sessions, options, adjust);
      std::map<int, int> n_of_look;  // look number -> lab runs per cell when it was taken
      for (const bench::AnytimeLook& look : looks.looks) {
        const int n = look.sessions * settings.session_runs;
        out.ns.push_back(n);
        out.looks.push_back(look.look);
        out.verdicts.push_back(look.verdict);
        std::string scopes;
        for (const auto& [scope, verdict] : look.scope_verdicts)
          scopes += (scopes.empty() ? "" : ";") + scope + "=" + analysis::to_string(verdict);
        out.scope_verdicts.push_back(scopes);
        n_of_look.emplace(look.look, n);
      }
      const auto n_at = [&](const std::optional<int>& look) {
        if (!look)
          return 0;
        const auto it = n_of_look.find(*look);
        return it == n_of_look.end() ? 0 : it->second;
      };
      const analysis::StudyData last =
          bench::gather_sessions(sim, sessions, sessions.size(), adjust);
      for (const auto& runs : sessions)
        out.lab_runs += static_cast<int>(runs.size());
      for (const analysis::SequenceMember& member : looks.last.members) {
        const analysis::MemberEvidence& e = member.evidence;
        MemberStat stat;
        stat.key = member.key;
        stat.scope = e.scope;
        stat.effect = e.kind == analysis::MemberKind::effect;
        stat.pooled = !stat.effect && !e.strategy.has_value();
        stat.opposite = e.opposite_sign;
        stat.label =
            e.scope + " " +
            (stat.effect ? e.a + " − " + e.b : (e.strategy ? *e.strategy : std::string("pooled"))) +
            " " + analysis::metric_name(e.metric);
        stat.estimate = e.estimate;
        stat.margin = e.margin;
        stat.sim_reference = e.sim_reference;
        stat.inside = e.inside;
        stat.differs = e.differs;
        stat.inside_n = n_at(member.inside_since);
        stat.differs_n = n_at(member.differs_since);
        stat.beyond_n = n_at(member.beyond_since);
        std::vector<std::string> setups;
        std::vector<core::StrategyId> strategies;
        for (const core::Setup& setup : analysis::setups_of(last, core::RunSource::real)) {
          if (e.scope == "all" || e.scope == setup.key())
            setups.push_back(setup.key());
        }
        for (const analysis::SequenceMember& other : looks.last.members) {
          const analysis::MemberEvidence& o = other.evidence;
          if (o.scope == e.scope && o.metric == e.metric && o.kind == analysis::MemberKind::level &&
              o.strategy)
            strategies.push_back(*o.strategy);
        }
        stat.sigma_d = sample_sd(member_units(last, setups, e, strategies));
        out.members.push_back(std::move(stat));
      }
      for (int n : settings.fixed_ns) {
        const auto count = static_cast<std::size_t>(n / settings.session_runs);
        out.fixed.push_back(fixed_verdict(bench::gather_sessions(sim, sessions, count, adjust), n));
      }
      out.done = true;
    }
  }
}

// Aggregates of one world over its campaigns.
struct WorldSummary {
  int campaigns = 0;
  int ever_contradicted = 0, ever_not_invalidated = 0, flips = 0;
  std::vector<int> contradicted_by, not_invalidated_by;        // per report N
  std::vector<int> first_not_invalidated;                      // N per campaign that reached it
  std::vector<int> fixed_contradicted, fixed_not_invalidated;  // per fixed N
  // Campaigns contradicted by the last look, by what contradicts (a campaign may count in
  // several): a level beyond its margin, an effect beyond its margin, an effect of the opposite
  // sign to sim's.
  int by_level = 0, by_effect = 0, by_opposite = 0;
};

struct MemberSummary {
  std::string key, label;
  bool effect = false;
  bool pooled = false;
  int campaigns = 0, with_sigma = 0;
  double shift_margins = 0.0;      // mean of estimate / margin
  double margin_over_sigma = 0.0;  // mean of margin / sigma_d
  int inside = 0, flagged_early = 0, flagged_late = 0, beyond = 0, bias = 0, opposite = 0;
};

WorldSummary summarize(const std::vector<Outcome>& outcomes, const std::vector<int>& report_ns,
                       std::size_t fixed_count) {
  WorldSummary sum;
  sum.contradicted_by.assign(report_ns.size(), 0);
  sum.not_invalidated_by.assign(report_ns.size(), 0);
  sum.fixed_contradicted.assign(fixed_count, 0);
  sum.fixed_not_invalidated.assign(fixed_count, 0);
  for (const Outcome& o : outcomes) {
    if (!o.done)
      continue;
    ++sum.campaigns;
    const auto has = [&](Verdict v, int by) {
      for (std::size_t i = 0; i < o.verdicts.size(); ++i) {
        if (o.verdicts[i] == v && o.ns[i] <= by)
          return true;
      }
      return false;
    };
    const int all = std::numeric_limits<int>::max();
    sum.ever_contradicted += has(Verdict::contradicted, all) ? 1 : 0;
    sum.ever_not_invalidated += has(Verdict::not_invalidated, all) ? 1 : 0;
    for (std::size_t j = 0; j < report_ns.size(); ++j) {
      sum.contradicted_by[j] += has(Verdict::contradicted, report_ns[j]) ? 1 : 0;
      sum.not_invalidated_by[j] += has(Verdict::not_invalidated, report_ns[j]) ? 1 : 0;
    }
    for (std::size_t i = 0; i < o.verdicts.size(); ++i) {
      if (o.verdicts[i] == Verdict::not_invalidated) {
        sum.first_not_invalidated.push_back(o.ns[i]);
        break;
      }
    }
    bool flip = false;
    for (std::size_t i = 0; i < o.verdicts.size(); ++i) {
      for (std::size_t k = i + 1; k < o.verdicts.size(); ++k) {
        flip =
            flip ||
            (o.verdicts[i] == Verdict::contradicted && o.verdicts[k] == Verdict::not_invalidated) ||
            (o.verdicts[i] == Verdict::not_invalidated && o.verdicts[k] == Verdict::contradicted);
      }
    }
    sum.flips += flip ? 1 : 0;
    if (!o.verdicts.empty() && o.verdicts.back() == Verdict::contradicted) {
      bool level = false, effect = false, opposite = false;
      for (const MemberStat& m : o.members) {
        level = level || (!m.effect && m.beyond_n > 0);
        effect = effect || (m.effect && m.beyond_n > 0);
        opposite = opposite || m.opposite;
      }
      sum.by_level += level ? 1 : 0;
      sum.by_effect += effect ? 1 : 0;
      sum.by_opposite += opposite ? 1 : 0;
    }
    for (std::size_t j = 0; j < fixed_count && j < o.fixed.size(); ++j) {
      sum.fixed_contradicted[j] += o.fixed[j] == Verdict::contradicted ? 1 : 0;
      sum.fixed_not_invalidated[j] += o.fixed[j] == Verdict::not_invalidated ? 1 : 0;
    }
  }
  return sum;
}

std::vector<MemberSummary> summarize_members(const std::vector<Outcome>& outcomes,
                                             const std::vector<int>& flag_ns) {
  std::vector<MemberSummary> out;
  for (const Outcome& o : outcomes) {
    if (!o.done)
      continue;
    for (const MemberStat& stat : o.members) {
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const MemberSummary& m) { return m.key == stat.key; });
      if (it == out.end()) {
        out.push_back(MemberSummary{stat.key, stat.label, stat.effect, stat.pooled});
        it = out.end() - 1;
      }
      ++it->campaigns;
      it->shift_margins += stat.margin > 0 ? stat.estimate / stat.margin : kNaN;
      if (std::isfinite(stat.sigma_d) && stat.sigma_d > 0) {
        ++it->with_sigma;
        it->margin_over_sigma += stat.margin / stat.sigma_d;
      }
      it->inside += stat.inside ? 1 : 0;
      const int flagged = stat.flagged_n();
      it->flagged_early += flagged > 0 && flagged <= flag_ns.front() ? 1 : 0;
      it->flagged_late += flagged > 0 && flagged <= flag_ns.back() ? 1 : 0;
      it->beyond += stat.beyond_n > 0 ? 1 : 0;
      it->bias += stat.inside && stat.differs ? 1 : 0;
      it->opposite += stat.opposite ? 1 : 0;
    }
  }
  for (MemberSummary& m : out) {
    m.shift_margins /= std::max(1, m.campaigns);
    m.margin_over_sigma = m.with_sigma > 0 ? m.margin_over_sigma / m.with_sigma : kNaN;
  }
  return out;
}

// "35", or "37.5" between two middle values; "–" when empty.
std::string median(std::vector<int> values) {
  if (values.empty())
    return "–";
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  if (values.size() % 2 == 1 || values[mid - 1] == values[mid])
    return std::to_string(values[mid]);
  return format("%.1f", (values[mid - 1] + values[mid]) / 2.0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The validator across lab sessions: a look after every session (anytime design)"};
  std::string params_file = std::string(PREYLAB_SOURCE_DIR) + "/sim/params/default.toml";
  Settings settings;
  int threads = 2;
  int equal_campaigns = 100;
  int other_campaigns = 50;
  std::string probabilities = "0.005,0.01";
  std::string strategies = "labella,alliance,li";
  std::string fixed_ns = "20,40";
  std::string report_ns_text = "10,20,30,40";
  std::string flag_ns_text = "10,30";
  std::string only;
  double inside_speed = 0.95;
  double beyond_speed = 0.7;
  double beyond_loss = 0.15;
  double beyond_give_up_s = 114.0;
  std::string csv_file, members_csv_file, table_file;
  app.add_option("--params", params_file, "Default world TOML (read at run time)");
  app.add_option("--threads", threads,
                 "Worker threads over campaigns (results do not depend on it)");
  app.add_option("--campaigns", equal_campaigns, "Campaigns of the equal world");
  app.add_option("--other-campaigns", other_campaigns, "Campaigns of every other world");
  app.add_option("--bench-seed", settings.bench_seed,
                 "Seed of the campaigns' sim seeds, lab seeds and instance orders");
  app.add_option("--robots", settings.design.colony_size, "Colony size of every setup");
  app.add_option("--probabilities", probabilities, "Prey probabilities (setups), comma-separated");
  app.add_option("--strategies", strategies, "Strategies, comma-separated");
  app.add_option("--sim-runs", settings.design.sim_runs,
                 "Sim runs per cell, on instances 0..n-1 (one per instance)");
  app.add_option("--sessions", settings.sessions, "Lab sessions per campaign (a look after each)");
  app.add_option("--session-runs", settings.session_runs, "Lab runs per cell in each session");
  app.add_option("--fixed-ns", fixed_ns, "Lab runs per cell of the fixed design's single looks");
  app.add_option("--report-ns", report_ns_text, "N of the 'by N' columns, comma-separated");
  app.add_option("--flag-ns", flag_ns_text, "Two N of the members' 'flagged by N' columns");
  app.add_option("--shift-strategy", settings.shift_strategy,
                 "one-margin world: the strategy whose level is moved");
  app.add_option("--shift-margins", settings.shift_margins,
                 "one-margin world: how far, in level margins (10 % of sim's mean)");
  app.add_option("--inside-speed", inside_speed, "inside world: search and carry speed factor");
  app.add_option("--beyond-speed", beyond_speed, "slower beyond world: speed factor");
  app.add_option("--beyond-loss", beyond_loss, "lossy beyond world: record loss probability");
  app.add_option("--beyond-give-up", beyond_give_up_s,
                 "give-up beyond world: search time limit (s)");
  app.add_option("--worlds", only, "Only these worlds, comma-separated (default all)");
  app.add_option("--csv", csv_file, "One row per world, campaign and look");
  app.add_option("--members-csv", members_csv_file,
                 "One row per world, campaign and level member at the last look");
  app.add_option("--table", table_file, "Write the Markdown tables here (default stdout)");
  CLI11_PARSE(app, argc, argv);

  const std::optional<sim::WorldParams> default_world = bench::load_world(params_file);
  if (!default_world)
    return 2;
  settings.world = *default_world;
  settings.design.prey_probabilities = parse_doubles(probabilities);
  settings.design.strategies = split(strategies);
  settings.fixed_ns = parse_ints(fixed_ns);
  const std::vector<int> report_ns = parse_ints(report_ns_text);
  const std::vector<int> flag_ns = parse_ints(flag_ns_text);
  const int n_max = settings.sessions * settings.session_runs;
  if (n_max > settings.design.sim_runs) {
    std::cerr << "anytime_bench: " << settings.sessions << " sessions x " << settings.session_runs
              << " runs need " << n_max << " instances; --sim-runs is " << settings.design.sim_runs
              << '\n';
    return 2;
  }
  for (int n : settings.fixed_ns) {
    if (n <= 0 || n > n_max || n % settings.session_runs != 0) {
      std::cerr << "anytime_bench: --fixed-ns " << n << " is not a whole number of sessions\n";
      return 2;
    }
  }
  if (flag_ns.size() != 2 || report_ns.empty()) {
    std::cerr << "anytime_bench: --flag-ns needs two values, --report-ns at least one\n";
    return 2;
  }

  // The worlds (lab worlds from the default world as read).
  sim::WorldParams equal = settings.world;
  equal.lost_record_probability = 0.0;
  equal.discard_run_probability = 0.0;
  const auto percent_text = [](double factor) {
    return sim::format_number(std::round(100.0 * (1.0 - factor) * 1e6) / 1e6);
  };
  std::vector<World> worlds;
  const auto add = [&](std::string name, std::string kind, std::string description,
                       sim::WorldParams lab, bench::Relabel relabel, bool shifted) {
    World w;
    w.name = name;
    w.kind = std::move(kind);
    w.description = std::move(description);
    w.pseudo = bench::PseudoCase{std::move(name), w.description, lab, relabel,
                                 !shifted && w.kind == "equal"};
    w.shifted = shifted;
    w.campaigns = w.kind == "equal" ? equal_campaigns : other_campaigns;
    worlds.push_back(std::move(w));
  };
  add("equal", "equal", "lab world = default world (independent noise)", equal,
      bench::Relabel::none, false);
  add("one-margin", "one margin",
      "equal world's runs, " + settings.shift_strategy + "'s level moved by " +
          sim::format_number(settings.shift_margins) + " margin (+10 % of sim's mean per setup)",
      equal, bench::Relabel::none, true);
  for (const auto& [kind, speed] : {std::pair<std::string, double>{"inside", inside_speed},
                                    std::pair<std::string, double>{"beyond", beyond_speed}}) {
    sim::WorldParams lab = equal;
    lab.search_speed_cm_s *= speed;
    lab.carry_speed_cm_s *= speed;
    add("slower-" + percent_text(speed), kind,
        "search and carry speed x " + sim::format_number(speed), lab, bench::Relabel::none, false);
  }
  {
    sim::WorldParams lab = equal;
    lab.lost_record_probability = beyond_loss;
    add("loss-" + sim::format_number(beyond_loss), "beyond",
        "RCX records lost with probability " + sim::format_number(beyond_loss), lab,
        bench::Relabel::none, false);
  }
  {
    sim::WorldParams lab = equal;
    lab.search_timeout_s = beyond_give_up_s;
    add("give-up-" + sim::format_number(beyond_give_up_s), "beyond",
        "search time limit " + sim::format_number(beyond_give_up_s) + " s (default " +
            sim::format_number(settings.world.search_timeout_s) + " s)",
        lab, bench::Relabel::none, false);
  }
  add("rotated", "rotated", "strategy labels rotated (labella -> alliance -> li -> labella)", equal,
      bench::Relabel::cyclic, false);
  if (!only.empty()) {
    std::vector<World> kept;
    for (const World& w : worlds) {
      if (("," + only + ",").find("," + w.name + ",") != std::string::npos)
        kept.push_back(w);
    }
    worlds = std::move(kept);
  }
  int campaigns = 0;
  int world_campaigns = 0;
  for (const World& w : worlds) {
    campaigns = std::max(campaigns, w.campaigns);
    world_campaigns += w.campaigns;
  }
  std::cerr << "anytime_bench: " << worlds.size() << " worlds, " << world_campaigns
            << " world campaigns on " << campaigns << " sim campaigns, " << settings.sessions
            << " sessions x " << settings.session_runs << " lab runs per cell, " << threads
            << " threads\n";

  std::vector<std::vector<Outcome>> outcomes(
      worlds.size(), std::vector<Outcome>(static_cast<std::size_t>(campaigns)));
  std::vector<double> task_seconds(static_cast<std::size_t>(campaigns), 0.0);
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::mutex print;
  const auto worker = [&] {
    for (int c = next.fetch_add(1); c < campaigns; c = next.fetch_add(1)) {
      const auto task_start = std::chrono::steady_clock::now();
      run_campaign(settings, worlds, c, outcomes);
      const auto now = std::chrono::steady_clock::now();
      task_seconds[static_cast<std::size_t>(c)] =
          std::chrono::duration<double>(now - task_start).count();
      const int finished = done.fetch_add(1) + 1;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      std::lock_guard<std::mutex> lock(print);
      std::cerr << "\ranytime_bench: " << finished << "/" << campaigns << " campaigns, "
                << format("%.0f", elapsed) << " s elapsed" << std::flush;
    }
  };
  bench::run_workers(threads, worker);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  {
    // Time per campaign index by how many worlds it ran.
    std::map<int, std::pair<double, int>> by_worlds;
    for (int c = 0; c < campaigns; ++c) {
      int active = 0;
      for (const World& w : worlds)
        active += c < w.campaigns ? 1 : 0;
      by_worlds[active].first += task_seconds[static_cast<std::size_t>(c)];
      by_worlds[active].second += 1;
    }
    std::cerr << "\nanytime_bench: " << format("%.1f", wall) << " s wall";
    for (const auto& [active, time] : by_worlds) {
      std::cerr << "; " << format("%.1f", time.first / time.second) << " s per campaign with "
                << active << " worlds (" << time.second << " campaigns)";
    }
    std::cerr << '\n';
  }

  if (!csv_file.empty()) {
    std::ofstream csv(csv_file);
    csv << "world,campaign,sim_seed,session,lab_runs_per_cell,look,verdict,scope_verdicts,"
           "fixed_verdict,levels_inside,levels_flagged,levels_beyond,effects_beyond\n";
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      for (std::size_t c = 0; c < outcomes[w].size(); ++c) {
        const Outcome& o = outcomes[w][c];
        if (!o.done)
          continue;
        for (std::size_t i = 0; i < o.verdicts.size(); ++i) {
          const int n = o.ns[i];
          std::string fixed;
          for (std::size_t j = 0; j < settings.fixed_ns.size(); ++j) {
            if (settings.fixed_ns[j] == n)
              fixed = analysis::to_string(o.fixed[j]);
          }
          int inside = 0, flagged = 0, beyond = 0, effects_beyond = 0;
          for (const MemberStat& stat : o.members) {
            if (stat.effect) {
              effects_beyond += stat.beyond_n > 0 && stat.beyond_n <= n ? 1 : 0;
              continue;
            }
            inside += stat.inside_n > 0 && stat.inside_n <= n ? 1 : 0;
            flagged += stat.flagged_n() > 0 && stat.flagged_n() <= n ? 1 : 0;
            beyond += stat.beyond_n > 0 && stat.beyond_n <= n ? 1 : 0;
          }
          csv << worlds[w].name << ',' << c << ',' << o.sim_seed << ',' << i + 1 << ',' << n << ','
              << o.looks[i] << ',' << analysis::to_string(o.verdicts[i]) << ','
              << o.scope_verdicts[i] << ',' << fixed << ',' << inside << ',' << flagged << ','
              << beyond << ',' << effects_beyond << '\n';
        }
      }
    }
  }
  if (!members_csv_file.empty()) {
    std::ofstream csv(members_csv_file);
    csv << "world,campaign,member,sim_reference,estimate,margin,shift_margins,sigma_d,margin_over_"
           "sigma_d,"
           "inside_since_n,differs_since_n,beyond_since_n,opposite_sign\n";
    csv.precision(10);
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      for (std::size_t c = 0; c < outcomes[w].size(); ++c) {
        for (const MemberStat& s : outcomes[w][c].members) {
          csv << worlds[w].name << ',' << c << ',' << s.key << ',' << s.sim_reference << ','
              << s.estimate << ',' << s.margin << ',' << s.estimate / s.margin << ',' << s.sigma_d
              << ',' << s.margin / s.sigma_d << ',' << s.inside_n << ',' << s.differs_n << ','
              << s.beyond_n << ',' << (s.opposite ? 1 : 0) << '\n';
        }
      }
    }
  }

  std::ostringstream table;
  std::vector<WorldSummary> summaries;
  std::vector<std::vector<MemberSummary>> member_summaries;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    summaries.push_back(summarize(outcomes[w], report_ns, settings.fixed_ns.size()));
    member_summaries.push_back(summarize_members(outcomes[w], flag_ns));
  }
  // Table 1: the anytime design's overall verdicts per world, a look after every session.
  table << "| world | what differs | campaigns | ever contradicted | ever not invalidated |";
  for (int n : report_ns)
    table << " not inv. by N = " << n << " |";
  table << " median N first not inv. (campaigns) |";
  for (int n : report_ns)
    table << " contradicted by N = " << n << " |";
  table << " campaigns with a flip | contradicted at N = " << n_max
        << " by: level beyond / effect beyond / opposite sign |\n|---|---|---|---|---|";
  for (std::size_t j = 0; j < 2 * report_ns.size() + 3; ++j)
    table << "---|";
  table << '\n';
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const WorldSummary& s = summaries[w];
    table << "| " << worlds[w].name << " (" << worlds[w].kind << ") | " << worlds[w].description
          << " | " << s.campaigns << " | " << percent(s.ever_contradicted, s.campaigns) << " | "
          << percent(s.ever_not_invalidated, s.campaigns) << " |";
    for (int v : s.not_invalidated_by)
      table << ' ' << percent(v, s.campaigns) << " |";
    table << ' ' << median(s.first_not_invalidated);
    if (!s.first_not_invalidated.empty())
      table << " (" << s.first_not_invalidated.size() << ")";
    table << " |";
    for (int v : s.contradicted_by)
      table << ' ' << percent(v, s.campaigns) << " |";
    table << ' ' << s.flips << " | " << s.by_level << " / " << s.by_effect << " / " << s.by_opposite
          << " |\n";
  }
  // Table 2: the fixed design beside it (one look at each fixed N, the same campaigns).
  table << "\n| world | campaigns |";
  for (int n : settings.fixed_ns)
    table << " N = " << n << " anytime (look " << n / settings.session_runs
          << "): contr. / not inv. | N = " << n << " fixed (one look): contr. / not inv. |";
  table << "\n|---|---|";
  for (std::size_t j = 0; j < 2 * settings.fixed_ns.size(); ++j)
    table << "---|";
  table << '\n';
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const WorldSummary& s = summaries[w];
    table << "| " << worlds[w].name << " | " << s.campaigns << " |";
    for (std::size_t j = 0; j < settings.fixed_ns.size(); ++j) {
      int contradicted = 0, not_invalidated = 0;
      for (const Outcome& o : outcomes[w]) {
        for (std::size_t i = 0; o.done && i < o.ns.size(); ++i) {
          if (o.ns[i] == settings.fixed_ns[j]) {
            contradicted += o.verdicts[i] == Verdict::contradicted ? 1 : 0;
            not_invalidated += o.verdicts[i] == Verdict::not_invalidated ? 1 : 0;
          }
        }
      }
      table << ' ' << percent(contradicted, s.campaigns) << " / "
            << percent(not_invalidated, s.campaigns) << " | "
            << percent(s.fixed_contradicted[j], s.campaigns) << " / "
            << percent(s.fixed_not_invalidated[j], s.campaigns) << " |";
    }
    table << '\n';
  }
  // Table 3: level members per world; table 4: effect members (last column: the level's bias
  // named, the effect's opposite sign).
  for (const bool effect : {false, true}) {
    table << "\n| world | " << (effect ? "effect" : "level") << " member | shift at N = " << n_max
          << " (margins) | margin / σ_d | inside by N = " << n_max
          << " | flagged by N = " << flag_ns[0] << " | flagged by N = " << flag_ns[1]
          << " | beyond by N = " << n_max << " | " << (effect ? "opposite sign" : "bias named")
          << " by N = " << n_max << " |\n|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      for (const MemberSummary& m : member_summaries[w]) {
        if (m.effect != effect)
          continue;
        table << "| " << worlds[w].name << " | " << m.label << " | "
              << format("%+.2f", m.shift_margins) << " | " << format("%.2f", m.margin_over_sigma)
              << " | " << percent(m.inside, m.campaigns) << " | "
              << percent(m.flagged_early, m.campaigns) << " | "
              << percent(m.flagged_late, m.campaigns) << " | " << percent(m.beyond, m.campaigns)
              << " | " << percent(effect ? m.opposite : m.bias, m.campaigns) << " |\n";
      }
    }
  }

  // The targets of issue 19, item 7, each with the measured number.
  const auto met = [](bool ok) { return ok ? "**met**" : "**missed**"; };
  const auto share = [](int k, int n) { return n > 0 ? static_cast<double>(k) / n : 0.0; };
  const auto index_of_n = [&](int n) -> std::optional<std::size_t> {
    for (std::size_t j = 0; j < report_ns.size(); ++j) {
      if (report_ns[j] == n)
        return j;
    }
    return std::nullopt;
  };
  table << "\nTargets (issue 19, item 7):\n\n";
  int total_flips = 0;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const World& world = worlds[w];
    const WorldSummary& s = summaries[w];
    const auto& members = member_summaries[w];
    total_flips += s.flips;
    if (world.kind == "equal") {
      table << "- " << world.name << ": ever contradicted <= 5 % (>= 100 campaigns): "
            << share_with_interval(s.ever_contradicted, s.campaigns) << " — "
            << (s.campaigns < 100 ? "**not shown** (fewer than 100 campaigns)"
                                  : met(share(s.ever_contradicted, s.campaigns) <= 0.05))
            << '\n';
      int eligible = 0, ok = 0;
      std::string misses;
      bool all_eligible = true;
      for (const MemberSummary& m : members) {
        if (m.effect)
          continue;
        if (!(m.margin_over_sigma >= 0.8)) {
          all_eligible = false;
          continue;
        }
        ++eligible;
        if (share(m.inside, m.campaigns) >= 0.8)
          ++ok;
        else
          misses += (misses.empty() ? "" : ", ") + m.label + " " + percent(m.inside, m.campaigns);
      }
      table << "- " << world.name
            << ": levels with margin / σ_d >= 0.8 inside their margin by N = " << n_max
            << " in >= 80 %: " << ok << " of " << eligible << " such levels"
            << (misses.empty() ? "" : " (below: " + misses + ")") << " — "
            << (eligible == 0 ? "**not shown** (no such level)" : met(ok == eligible)) << '\n';
      if (const auto j = index_of_n(n_max)) {
        table << "- " << world.name << ": overall not invalidated by N = " << n_max << ": "
              << share_with_interval(s.not_invalidated_by[*j], s.campaigns)
              << (all_eligible
                      ? " (every level has margin / σ_d >= 0.8) — " +
                            std::string(met(share(s.not_invalidated_by[*j], s.campaigns) >= 0.8))
                      : " (not every level has margin / σ_d >= 0.8: no target)")
              << '\n';
      }
    } else if (world.kind == "one margin") {
      table << "- " << world.name << ": ever contradicted <= 5 %: "
            << share_with_interval(s.ever_contradicted, s.campaigns) << " — "
            << met(share(s.ever_contradicted, s.campaigns) <= 0.05)
            << "; ever not invalidated <= 5 %: "
            << share_with_interval(s.ever_not_invalidated, s.campaigns) << " — "
            << met(share(s.ever_not_invalidated, s.campaigns) <= 0.05) << '\n';
    } else if (world.kind == "inside") {
      table << "- " << world.name << ": ever contradicted <= 5 %: "
            << share_with_interval(s.ever_contradicted, s.campaigns) << " — "
            << met(share(s.ever_contradicted, s.campaigns) <= 0.05) << "; not invalidated by N =";
      for (std::size_t j = 0; j < report_ns.size(); ++j)
        table << (j ? ", " : " ") << report_ns[j] << ": "
              << percent(s.not_invalidated_by[j], s.campaigns);
      table << " (median first N " << median(s.first_not_invalidated) << ")\n";
    } else if (world.kind == "beyond") {
      table << "- " << world.name << ": ever not invalidated <= 5 %: "
            << share_with_interval(s.ever_not_invalidated, s.campaigns) << " — "
            << met(share(s.ever_not_invalidated, s.campaigns) <= 0.05) << '\n';
      for (const bool pooled : {true, false}) {
        int eligible = 0, ok = 0;
        std::string list;
        for (const MemberSummary& m : members) {
          if (m.effect || m.pooled != pooled || !(std::fabs(m.shift_margins) >= 1.5))
            continue;
          ++eligible;
          const int flagged = pooled ? m.flagged_early : m.flagged_late;
          ok += share(flagged, m.campaigns) >= 0.8 ? 1 : 0;
          list += (list.empty() ? "" : ", ") + m.label + " " + format("%+.1f", m.shift_margins) +
                  ": " + percent(flagged, m.campaigns);
        }
        table << "- " << world.name << ": " << (pooled ? "pooled" : "single-strategy")
              << " levels >= 1.5 margins away flagged by N = " << (pooled ? flag_ns[0] : flag_ns[1])
              << " in >= 80 %: " << ok << " of " << eligible
              << (list.empty() ? "" : " (" + list + ")") << " — "
              << (eligible == 0 ? "**not applicable** (no such level)" : met(ok == eligible))
              << '\n';
      }
      // The contradiction target applies where a level is >= 2 margins away with margin / σ_d
      // >= 0.8; the largest such level is named.
      const MemberSummary* largest = nullptr;
      for (const MemberSummary& m : members) {
        if (!m.effect && std::fabs(m.shift_margins) >= 2.0 && m.margin_over_sigma >= 0.8 &&
            (largest == nullptr || std::fabs(m.shift_margins) > std::fabs(largest->shift_margins)))
          largest = &m;
      }
      const auto j = index_of_n(n_max);
      const int contradicted = j ? s.contradicted_by[*j] : s.ever_contradicted;
      table << "- " << world.name << ": contradicted by N = " << n_max
            << " in >= 80 % where a level is >= 2 margins away with margin / σ_d >= 0.8: "
            << share_with_interval(contradicted, s.campaigns) << " — ";
      if (largest != nullptr) {
        table << met(share(contradicted, s.campaigns) >= 0.8) << " (largest such level "
              << largest->label << " " << format("%+.2f", largest->shift_margins)
              << " margins, margin / σ_d " << format("%.2f", largest->margin_over_sigma) << ")\n";
      } else {
        table << "**not applicable** (no level >= 2 margins away with margin / σ_d >= 0.8)\n";
      }
    } else if (world.kind == "rotated") {
      if (const auto j = index_of_n(10)) {
        table << "- " << world.name << ": contradicted by N = " << report_ns[*j]
              << " in >= 95 %: " << share_with_interval(s.contradicted_by[*j], s.campaigns) << " — "
              << met(share(s.contradicted_by[*j], s.campaigns) >= 0.95) << '\n';
      }
    }
  }
  table << "- flips (a campaign's overall verdict going between contradicted and not invalidated "
           "from one look to a later one), all worlds: "
        << total_flips << " — " << met(total_flips == 0) << '\n';

  bench::write_text_or_stdout(table_file, table.str());
  return 0;
}
