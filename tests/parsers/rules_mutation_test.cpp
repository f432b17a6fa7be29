// Mutation tests of the semantic rules (docs/formats.md, "Semantic rules"), through files: a
// valid instance and run, written as a simulator log, as an event CSV and as a lab session
// (manifest + RCX downloads), are imported clean; each copy below is changed to break exactly
// one rule and must be refused by that rule alone, at the file:line of the offending event,
// in every format that can express the break (RCX downloads carry no prey index, so the prey
// rules are tested with the simulator log and the CSV). Where RCX records were lost, a break of
// a trial rule is a note, and the import is accepted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "parsers/load_inputs.hpp"

namespace preylab::parsers {
namespace {

namespace fs = std::filesystem;

struct Ev {
  long t_ms;
  int robot;
  char code;          // simulator log code: L G D F B P
  std::string value;  // "" = none
};

// Two robots: robot 1 delivers prey 0 and gives up once; robot 2 delivers prey 1 (sorted by
// time, then robot).
std::vector<Ev> valid_events() {
  return {{0, 1, 'P', "0.033"}, {0, 2, 'P', "0.033"}, {1000, 1, 'L', ""},
          {2000, 2, 'L', ""},   {20000, 1, 'G', "0"}, {50000, 2, 'G', "1"},
          {60000, 1, 'D', "0"}, {60000, 1, 'B', ""},  {60000, 1, 'P', "0.04"},
          {90000, 2, 'D', "1"}, {90000, 2, 'B', ""},  {100000, 1, 'L', ""},
          {328000, 1, 'F', ""}, {340000, 1, 'B', ""}, {340000, 1, 'P', "0.03"}};
}

// The instance: the example geometry of docs/formats.md §1 (240 cm arena, 30 cm nest).
std::vector<std::string> valid_prey() {
  return {"12 35.2 -80.1", "40 -3.0 100.0", "95 60.5 12.0"};
}

std::string instance_text(const std::vector<std::string>& prey) {
  std::string text =
      "# preylab-instance 1\nid p0.01-s0001\nprey_probability 0.01\nduration_s 600\n"
      "arena_diameter_cm 240\nnest_radius_cm 30\nprey_count " +
      std::to_string(prey.size()) + "\nprey\n";
  for (const auto& line : prey)
    text += line + "\n";
  return text + "end\n";
}
constexpr int kFirstPreyLine = 9;

std::string hash_of(const std::string& instance) {
  std::istringstream in(instance);
  auto parsed = parse_instance(in, "i");
  return parsed.ok() ? parsed->content_hash : std::string();
}

const char* csv_kind(char code) {
  switch (code) {
    case 'L':
      return "left_nest";
    case 'G':
      return "prey_gripped";
    case 'D':
      return "prey_deposited";
    case 'F':
      return "gave_up";
    case 'B':
      return "back_in_nest";
    default:
      return "parameter";
  }
}

int rcx_code(char code) {
  return static_cast<int>(std::string("LGDFBP").find(code)) + 1;
}

enum class Format { simlog, csv, rcx };

struct Written {
  fs::path folder;
  std::string run_file;  // where the events are (for RCX: robot<N>.rcx of the offender)
  int line = 0;          // line of the offending event
};

// Writes the instance and the run in `format`; `offender` is an index into `events`;
// `lost` (RCX only) skips a sequence number before the offender's record.
Written write_inputs(const fs::path& folder, Format format, const std::vector<Ev>& events,
                     const std::vector<std::string>& prey, std::size_t offender, bool lost) {
  fs::remove_all(folder);
  fs::create_directories(folder);
  const std::string instance = instance_text(prey);
  std::ofstream(folder / "p0.01-s0001.instance") << instance;
  Written out{folder, "", 0};
  if (format == Format::simlog) {
    std::ofstream file(folder / "r.simlog");
    file << "# preylab-simlog 1\nsimulator preylab-sim 0.1.0\nstrategy labella\ncolony_size 2\n"
            "prey_probability 0.01\ninstance_id p0.01-s0001\ninstance_hash "
         << hash_of(instance) << "\nduration_s 600\nevents\n";
    for (const Ev& e : events)
      file << e.t_ms << ' ' << e.robot << ' ' << e.code << (e.value.empty() ? "" : " ") << e.value
           << '\n';
    file << "end " << events.size() << '\n';
    out.run_file = "r.simlog";
    out.line = 10 + static_cast<int>(offender);
  } else if (format == Format::csv) {
    std::ofstream file(folder / "r.csv");
    file << "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,"
            "seed,duration_s,t_ms,robot,event,value\n";
    for (const Ev& e : events) {
      file << "r1,sim,2,0.01,labella,NA,p0.01-s0001,NA,600," << e.t_ms << ',' << e.robot << ','
           << csv_kind(e.code) << ',' << (e.value.empty() ? "NA" : e.value) << '\n';
    }
    out.run_file = "r.csv";
    out.line = 2 + static_cast<int>(offender);
  } else {
    std::ofstream manifest(folder / "session.toml");
    manifest << "format = \"preylab-lab-session\"\nversion = 1\ndate = \"2005-03-14\"\n"
                "operator = \"lab operator\"\n"
                "emulated = true\n\n[[runs]]\ncolony_size = 2\nprey_probability = 0.01\n"
                "strategy = \"labella\"\ninstance = \"p0.01-s0001.instance\"\n"
                "duration_s = 600\n";
    for (int robot = 1; robot <= 2; ++robot) {
      manifest << "\n[[runs.robots]]\nid = " << robot << "\nfile = \"robot" << robot << ".rcx\"\n";
      std::ofstream file(folder / ("robot" + std::to_string(robot) + ".rcx"));
      file << "RCXLOG 1\nROBOT " << robot << "\nPROGRAM labella\nSCALE 10000\n";
      int sequence = 0;
      int line = 4;
      for (std::size_t i = 0; i < events.size(); ++i) {
        const Ev& e = events[i];
        if (e.robot != robot)
          continue;
        sequence += (lost && i == offender) ? 2 : 1;
        const long value =
            e.code == 'P' ? std::lround(std::stod(e.value) * 10000) : 0;  // fixed point
        file << sequence << ' ' << e.t_ms << ' ' << rcx_code(e.code) << ' ' << value << '\n';
        ++line;
        if (i == offender) {
          out.run_file = "robot" + std::to_string(robot) + ".rcx";
          out.line = line;
        }
      }
      file << "END " << sequence << " OK\n";
    }
  }
  return out;
}

core::ImportBatch load(const fs::path& folder) {
  LoadOptions options;
  options.paths = {folder.string()};
  return load_inputs(options);
}

std::string listing(const std::vector<core::Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics)
    out += d.to_string() + "\n";
  return out;
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("preylab-rules-mutation-" + std::to_string(::getpid())) /
         name;
}

struct Mutation {
  std::string rule;
  std::function<void(std::vector<Ev>&, std::vector<std::string>&)> change;
  long offender_t_ms;  // the offending event: the first with this time, robot and code
  int offender_robot;
  char offender_code;
  std::vector<Format> formats;
  int offender_copy = 0;  // which of the events with that time, robot and code (0 = first)
};

std::size_t find_event(const std::vector<Ev>& events, const Mutation& m) {
  int copy = m.offender_copy;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].t_ms == m.offender_t_ms && events[i].robot == m.offender_robot &&
        events[i].code == m.offender_code && copy-- == 0)
      return i;
  }
  return events.size();
}

// Erases the event at (t, robot, code); inserts `e` before the first later event.
void erase(std::vector<Ev>& events, long t, int robot, char code) {
  std::erase_if(events,
                [&](const Ev& e) { return e.t_ms == t && e.robot == robot && e.code == code; });
}
void insert(std::vector<Ev>& events, const Ev& e) {
  auto it = events.begin();
  while (it != events.end() && (it->t_ms < e.t_ms || (it->t_ms == e.t_ms && it->robot <= e.robot)))
    ++it;
  events.insert(it, e);
}
void set_value(std::vector<Ev>& events, long t, int robot, char code, const std::string& value) {
  for (Ev& e : events) {
    if (e.t_ms == t && e.robot == robot && e.code == code)
      e.value = value;
  }
}

const std::vector<Format> kAll = {Format::simlog, Format::csv, Format::rcx};
const std::vector<Format> kWithPrey = {Format::simlog, Format::csv};

std::vector<Mutation> mutations() {
  using E = std::vector<Ev>;
  using P = std::vector<std::string>;
  return {
      // A second leave without return (the example): robot 1's grip, deposit and
      // return are gone, so it leaves at 1 s and again at 100 s.
      {"leave-while-out",
       [](E& e, P&) {
         erase(e, 20000, 1, 'G');
         erase(e, 60000, 1, 'D');
         erase(e, 60000, 1, 'B');
       },
       100000, 1, 'L', kAll},
      {"back-without-leave",
       [](E& e, P&) {
         insert(e, {500, 2, 'B', ""});
       },
       500, 2, 'B', kAll},
      {"back-mid-trial", [](E& e, P&) { erase(e, 328000, 1, 'F'); }, 340000, 1, 'B', kAll},
      {"give-up-outside-search",
       [](E& e, P&) {
         insert(e, {330000, 1, 'F', ""});
       },
       330000, 1, 'F', kAll},
      {"grip-outside-search",
       [](E& e, P&) {
         insert(e, {330000, 1, 'G', ""});
         insert(e, {335000, 1, 'D', ""});
       },
       330000, 1, 'G', kAll},
      {"grip-while-holding",
       [](E& e, P&) {
         insert(e, {30000, 1, 'G', "0"});
       },
       30000, 1, 'G', kAll},
      {"deposit-without-grip", [](E& e, P&) { erase(e, 20000, 1, 'G'); }, 60000, 1, 'D', kAll},
      {"deposit-other-prey", [](E& e, P&) { set_value(e, 60000, 1, 'D', "2"); }, 60000, 1, 'D',
       kWithPrey},
      {"prey-held-twice",
       [](E& e, P&) {
         set_value(e, 50000, 2, 'G', "0");
         set_value(e, 90000, 2, 'D', "");
       },
       50000, 2, 'G', kWithPrey},
      {"prey-gripped-after-delivery",
       [](E& e, P&) {
         erase(e, 50000, 2, 'G');
         insert(e, {70000, 2, 'G', "0"});
         set_value(e, 90000, 2, 'D', "");
       },
       70000, 2, 'G', kWithPrey},
      {"prey-deposited-twice",
       [](E& e, P&) {
         set_value(e, 50000, 2, 'G', "");
         set_value(e, 90000, 2, 'D', "0");
       },
       90000, 2, 'D', kWithPrey},
      {"prey-not-appeared",
       [](E& e, P&) {
         set_value(e, 20000, 1, 'G', "2");
         set_value(e, 60000, 1, 'D', "2");
       },
       20000, 1, 'G', kWithPrey},
      {"prey-index-invalid",
       [](E& e, P&) {
         set_value(e, 20000, 1, 'G', "7");
         set_value(e, 60000, 1, 'D', "7");
       },
       20000, 1, 'G', kWithPrey},
      // The event-level rules a file can express (a negative time and a robot outside
      // 1..colony_size are refused by the parsers first; RCX takes the robot from its header).
      // A copied row is reported once, at the copy, and not again as a step of the trial.
      {"duplicate-event",
       [](E& e, P&) {
         insert(e, {90000, 2, 'D', "1"});
       },
       90000, 2, 'D', kAll, /*offender_copy=*/1},
      // Robot 1 is resting since 340 s: leaving again is fine but for the time.
      {"event-after-end",
       [](E& e, P&) {
         insert(e, {601000, 1, 'L', ""});
       },
       601000, 1, 'L', kAll},
      // labella learns a leave probability, in (0, 1] per second.
      {"parameter-out-of-range", [](E& e, P&) { set_value(e, 60000, 1, 'P', "1.5"); }, 60000, 1,
       'P', kAll},
  };
}

TEST(RulesMutation, TheValidFilesImportCleanInEveryFormat) {
  for (Format format : kAll) {
    const Written w =
        write_inputs(scratch("valid"), format, valid_events(), valid_prey(), 0, false);
    const auto batch = load(w.folder);
    EXPECT_TRUE(batch.diagnostics.empty()) << listing(batch.diagnostics);
    EXPECT_EQ(batch.runs.size(), 1u);
  }
}

TEST(RulesMutation, EachBrokenRuleIsRefusedByThatRuleAtTheOffendingLine) {
  for (const Mutation& m : mutations()) {
    std::vector<Ev> events = valid_events();
    std::vector<std::string> prey = valid_prey();
    m.change(events, prey);
    const std::size_t offender = find_event(events, m);
    ASSERT_LT(offender, events.size()) << m.rule;
    for (Format format : m.formats) {
      const Written w = write_inputs(scratch(m.rule), format, events, prey, offender, false);
      const auto batch = load(w.folder);
      SCOPED_TRACE(m.rule + " in " + w.run_file + "\n" + listing(batch.diagnostics));
      ASSERT_FALSE(batch.diagnostics.empty());
      EXPECT_TRUE(batch.runs.empty());
      for (const auto& d : batch.diagnostics) {
        EXPECT_EQ(d.code, m.rule);
        EXPECT_EQ(d.severity, core::Severity::error);
      }
      const core::Diagnostic& first = batch.diagnostics.front();
      EXPECT_EQ(fs::path(first.where.file).filename().string(), w.run_file);
      EXPECT_EQ(first.where.line, w.line);
    }
  }
}

// The rules that compare two events name the other one too (file:line).
// Replaces every occurrence of `from` in a written file (the run's header fields; a CSV row
// repeats them on every line); at least one must be there.
void replace_all(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  ASSERT_NE(text.find(from), std::string::npos) << from << " in " << file;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  std::ofstream(file, std::ios::trunc) << text;
}

// The two whole-run rules a file states in its header: a run declared longer than its
// instance (700 s on a 600 s instance), and a rest time longer than the whole run (the fixed
// strategy, whose parameter is a rest time in s: 700 s in a 600 s run; a warning).
TEST(RulesMutation, EachBrokenWholeRunRuleIsReportedByThatRuleAlone) {
  struct Case {
    std::string rule;
    core::Severity severity;
    std::string simlog_from, simlog_to, csv_from, csv_to;
  };
  const std::vector<Case> cases = {
      {"run-longer-than-instance", core::Severity::error, "duration_s 600", "duration_s 700",
       ",600,", ",700,"},
      {"parameter-exceeds-run", core::Severity::warning, "strategy labella\n", "strategy fixed\n",
       "labella,NA", "fixed,NA"},
  };
  for (const Case& c : cases) {
    for (Format format : kWithPrey) {
      std::vector<Ev> events = valid_events();
      if (c.rule == "parameter-exceeds-run") {
        for (Ev& e : events) {
          if (e.code == 'P')
            e.value = e.t_ms == 60000 && e.robot == 1 ? "700" : "30";
        }
      }
      const Written w = write_inputs(scratch(c.rule), format, events, valid_prey(), 0, false);
      const fs::path file = w.folder / w.run_file;
      if (format == Format::simlog)
        replace_all(file, c.simlog_from, c.simlog_to);
      else
        replace_all(file, c.csv_from, c.csv_to);
      const auto batch = load(w.folder);
      SCOPED_TRACE(c.rule + " in " + w.run_file + "\n" + listing(batch.diagnostics));
      ASSERT_FALSE(batch.diagnostics.empty());
      for (const auto& d : batch.diagnostics) {
        EXPECT_EQ(d.code, c.rule);
        EXPECT_EQ(d.severity, c.severity);
      }
      EXPECT_EQ(fs::path(batch.diagnostics.front().where.file).filename().string(), w.run_file);
      // An error refuses the run; a warning keeps it (strict import refuses warnings later).
      EXPECT_EQ(batch.runs.size(), c.severity == core::Severity::error ? 0u : 1u);
    }
  }
}

TEST(RulesMutation, ABreakNamesBothEvents) {
  std::vector<Ev> events = valid_events();
  std::vector<std::string> prey = valid_prey();
  mutations()[0].change(events, prey);  // leave-while-out: the other event is the leave at 1 s
  const Written w = write_inputs(scratch("both"), Format::simlog, events, prey, 0, false);
  const auto batch = load(w.folder);
  ASSERT_EQ(batch.diagnostics.size(), 1u) << listing(batch.diagnostics);
  const std::string& message = batch.diagnostics[0].message;
  EXPECT_NE(message.find("left_nest of robot 1 at 1 s"), std::string::npos) << message;
  EXPECT_NE(message.find("r.simlog:12"), std::string::npos) << message;
}

// A record lost in the download explains a broken trial: a note, and the run is imported.
TEST(RulesMutation, LostRcxRecordsTurnATrialBreakIntoANote) {
  for (std::size_t i = 0; i < 7; ++i) {  // the trial rules, tested with RCX above
    const Mutation m = mutations()[i];
    std::vector<Ev> events = valid_events();
    std::vector<std::string> prey = valid_prey();
    m.change(events, prey);
    const std::size_t offender = find_event(events, m);
    const Written w = write_inputs(scratch(m.rule + "-lost"), Format::rcx, events, prey, offender,
                                   /*lost=*/true);
    const auto batch = load(w.folder);
    SCOPED_TRACE(m.rule + "\n" + listing(batch.diagnostics));
    EXPECT_FALSE(core::has_errors(batch.diagnostics));
    ASSERT_EQ(batch.runs.size(), 1u);
    bool explained = false;
    for (const auto& d : batch.diagnostics) {
      EXPECT_EQ(d.severity, core::Severity::note);
      explained = explained || (d.code == "records-lost-inconsistency" &&
                                d.message.find(m.rule) != std::string::npos);
    }
    EXPECT_TRUE(explained);
  }
}

struct InstanceMutation {
  std::string rule;
  std::size_t prey;  // the prey line changed
  std::string line;
};

TEST(RulesMutation, EachBrokenInstanceRuleIsRefusedAtThePreyLine) {
  const std::vector<InstanceMutation> changes = {
      {"prey-outside-arena", 1, "40 -3.0 130.0"},  // 130 cm > 120 cm from the centre
      {"prey-in-nest", 1, "40 -3.0 10.0"},         // 10.4 cm < 30 cm
      {"prey-after-end", 2, "700 60.5 12.0"},      // after the 600 s
  };
  for (const InstanceMutation& c : changes) {
    std::vector<std::string> prey = valid_prey();
    prey[c.prey] = c.line;
    const Written w = write_inputs(scratch(c.rule), Format::simlog, valid_events(), prey, 0, false);
    const auto batch = load(w.folder);
    SCOPED_TRACE(c.rule + "\n" + listing(batch.diagnostics));
    ASSERT_EQ(batch.diagnostics.size(), 1u);
    EXPECT_EQ(batch.diagnostics[0].code, c.rule);
    EXPECT_EQ(batch.diagnostics[0].severity, core::Severity::error);
    EXPECT_EQ(batch.diagnostics[0].where.line, kFirstPreyLine + static_cast<int>(c.prey));
    EXPECT_EQ(fs::path(batch.diagnostics[0].where.file).filename(), "p0.01-s0001.instance");
  }
}

}  // namespace
}  // namespace preylab::parsers
