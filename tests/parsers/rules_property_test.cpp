// Property test of the semantic rules (docs/formats.md, "Semantic rules"): the simulator never
// produces what the checks refuse. 1000 random runs of each built-in strategy from the
// simulator and 1000 from its lab profile (emulated RCX downloads), each written in every
// format that can hold it (instance, simulator log, event CSV; RCX downloads with their lab
// session), read back and checked: no error and no warning, and from the simulator not even a
// note. An emulated run may carry the notes its lost records explain (`sequence-gap`,
// `records-lost-inconsistency`), never more.
//
// Small worlds keep this at a few seconds of ctest time: a 60 cm arena, a 40 s search timeout
// and 240 s runs at 250 ms control steps still go through every trial path (grip, deposit,
// give-up, halts and lost records, counted below), while the 1-hour runs of a campaign would
// take minutes.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "parsers/load_inputs.hpp"
#include "sim/campaign.hpp"
#include "sim/instances.hpp"
#include "sim/world.hpp"

namespace preylab {
namespace {

constexpr int kRunsPerStrategy = 1000;
constexpr core::Millis kDurationMs = 240'000;

sim::WorldParams small_world(sim::WorldParams params) {
  params.arena_radius_cm = 60.0;
  params.nest_radius_cm = 20.0;
  params.deposit_radius_cm = 12.0;
  params.search_timeout_s = 40.0;
  params.control_step_ms = 250.0;
  return params;
}

// Findings that are neither errors nor warnings nor one of `allowed_notes`.
std::string unexpected(const std::vector<core::Diagnostic>& findings,
                       const std::set<std::string>& allowed_notes) {
  std::string out;
  for (const auto& d : findings) {
    if (d.severity != core::Severity::note || !allowed_notes.contains(d.code))
      out += d.to_string() + "\n";
  }
  return out;
}

struct Counts {
  std::map<core::EventKind, int> events;
  int notes = 0;
  int halted = 0;
};

void count(const core::Run& run, Counts& counts) {
  for (const core::Event& e : run.events)
    ++counts.events[e.kind];
}

template <class T>
T read_back(const core::Expected<T>& parsed, const std::string& what) {
  EXPECT_TRUE(parsed.ok()) << what << "\n"
                           << (parsed.diagnostics().empty()
                                   ? std::string()
                                   : parsed.diagnostics().front().to_string());
  return parsed.ok() ? *parsed : T{};
}

core::Instance instance_for(double p, int index, const sim::WorldParams& world) {
  core::Instance generated = sim::generate_instance(p, index, 7, kDurationMs, world);
  sim::finalize_instance(generated, world);
  std::stringstream text;
  parsers::write_instance(text, generated);
  core::Instance instance = read_back(parsers::parse_instance(text, "i.instance"), "instance");
  EXPECT_EQ(unexpected(core::check_instance(instance, {"i.instance", 0, 0}), {}), "");
  return instance;
}

std::vector<core::Diagnostic> check(const core::Run& run, const core::Instance& instance) {
  core::RunCheckContext context;
  context.instance = &instance;
  context.where = {"run", 0, 0};
  return core::check_run(run, context);
}

// A simulated run through the simulator log and the event CSV.
void check_sim_run(const core::Run& run, const core::Instance& instance, Counts& counts) {
  std::stringstream simlog;
  parsers::write_simlog(simlog, run);
  const core::Run from_log = read_back(parsers::parse_simlog(simlog, "r.simlog"), "simlog");
  ASSERT_EQ(unexpected(check(from_log, instance), {}), "") << run.id;
  std::stringstream csv;
  parsers::write_events_csv(csv, {run});
  const auto from_csv = read_back(parsers::parse_events_csv(csv, "r.csv"), "csv");
  ASSERT_EQ(from_csv.size(), 1u);
  ASSERT_EQ(unexpected(check(from_csv[0], instance), {}), "") << run.id;
  count(from_log, counts);
}

// An emulated lab run through its RCX downloads and lab session.
void check_lab_run(const sim::CampaignTask& task, const core::Instance& instance,
                   const sim::WorldParams& lab, Counts& counts) {
  const sim::EmulatedRun emulated = sim::emulate_lab_run(task, instance, kDurationMs, lab, 11);
  std::vector<parsers::RcxDownload> downloads;
  for (const auto& download : emulated.downloads) {
    std::stringstream text;
    parsers::write_rcx(text, download);
    downloads.push_back(read_back(parsers::parse_rcx(text, "r.rcx"), "rcx"));
  }
  parsers::LabSession session;
  session.date = "2005-02-14";
  session.emulated = true;
  const auto run = read_back(
      parsers::assemble_lab_run(session, emulated.entry, instance, downloads, "session.toml"),
      "lab run");
  const auto findings = check(run, instance);
  ASSERT_EQ(unexpected(findings, {"records-lost-inconsistency"}), "") << run.id;
  counts.notes += static_cast<int>(findings.size());
  counts.halted += run.status == core::RunStatus::discarded;
  count(run, counts);
}

TEST(RulesProperty, TheSimulatorAndItsLabProfileNeverBreakARule) {
  const sim::WorldParams world = small_world({});
  sim::WorldParams lab = small_world(sim::lab_profile_params());
  // More lost records and halts than the lab profile's, so that they occur in 1000 runs.
  lab.lost_record_probability = 0.02;
  lab.discard_run_probability = 0.1;
  for (const sim::StrategyInfo& strategy : sim::strategy_registry()) {
    Counts sim_counts;
    Counts lab_counts;
    for (int k = 0; k < kRunsPerStrategy; ++k) {
      const double p = 0.01 * (1 + k % 5);
      const core::Setup setup{1 + k % 4, p};
      const core::Instance instance = instance_for(p, k, world);
      const sim::RunSpec spec{setup, &strategy,  &instance, sim::run_seed(3, setup, k),
                              k,     kDurationMs};
      core::Run run = sim::simulate_run(spec, world);
      ASSERT_NO_FATAL_FAILURE(check_sim_run(run, instance, sim_counts));
      ASSERT_NO_FATAL_FAILURE(
          check_lab_run(sim::CampaignTask{setup, strategy.id, k}, instance, lab, lab_counts));
    }
    // The runs went through every path of a trial (else the property says little).
    for (const Counts* counts : {&sim_counts, &lab_counts}) {
      for (core::EventKind kind : {core::EventKind::left_nest, core::EventKind::prey_gripped,
                                   core::EventKind::prey_deposited, core::EventKind::gave_up,
                                   core::EventKind::back_in_nest}) {
        EXPECT_GT(counts->events.count(kind) > 0 ? counts->events.at(kind) : 0, 0)
            << strategy.id << " " << core::to_string(kind);
      }
    }
    EXPECT_GT(lab_counts.halted, 0) << strategy.id;
    EXPECT_GT(lab_counts.notes, 0) << strategy.id << ": no lost record was explained";
  }
}

}  // namespace
}  // namespace preylab
