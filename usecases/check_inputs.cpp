#include "usecases/check_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "core/study_store.hpp"
#include "parsers/formats.hpp"

namespace preylab::usecases {

namespace {

std::string key_of(const core::Run& run) {
  return run.id.empty() ? core::run_key(run) : run.id;
}

std::string first_file(const core::Run& run) {
  return run.provenance.files.empty() ? std::string() : run.provenance.files.front().path;
}

core::Diagnostic conflict(const std::string& file, const std::string& code, std::string message) {
  return core::Diagnostic{core::Severity::error, core::SourcePosition{file, 0, 0}, code,
                          std::move(message)};
}

// Conflicts with the study and within the batch: what StudyStore::import_batch would refuse.
int add_conflicts(CheckResult& result, const core::StudyStore* study, bool replace) {
  int conflicts = 0;
  std::map<std::string, std::size_t> first_with_key;
  for (std::size_t i = 0; i < result.batch.runs.size(); ++i) {
    const core::Run& run = result.batch.runs[i];
    const RunState state = result.run_states[i];
    if (state == RunState::repeated) {
      const core::Run& first = result.batch.runs[first_with_key.at(key_of(run))];
      if (!same_run_content(first, run)) {
        ++conflicts;
        result.batch.diagnostics.push_back(
            conflict(first_file(run), "run-conflict",
                     "run " + key_of(run) +
                         " appears twice in these inputs with different "
                         "content; the first copy is in " +
                         first_file(first)));
      }
      continue;
    }
    first_with_key.emplace(key_of(run), i);
    if (state == RunState::changed && !replace) {
      ++conflicts;
      result.batch.diagnostics.push_back(
          conflict(first_file(run), "run-conflict",
                   "run " + key_of(run) +
                       " is in the study with other content; `import --replace` would make "
                       "this the current version (the old one is kept)"));
    }
  }
  if (study == nullptr)
    return conflicts;
  for (const core::Instance& instance : result.batch.instances) {
    if (const auto stored = study->load_instance(instance.id);
        stored && stored->content_hash != instance.content_hash) {
      ++conflicts;
      std::string file;  // the instance file that holds it (instances are small: read again)
      for (const core::RawFile& raw : result.batch.files) {
        if (raw.format != "instance" || !file.empty())
          continue;
        std::istringstream in(raw.bytes);
        const auto parsed = parsers::parse_instance(in, raw.path);
        if (parsed.ok() && parsed->id == instance.id)
          file = raw.path;
      }
      result.batch.diagnostics.push_back(
          conflict(file, "instance-conflict",
                   "instance " + instance.id + " is in the study with other prey (stored hash " +
                       stored->content_hash + ", new hash " + instance.content_hash +
                       "); give the new instance another id"));
    }
  }
  return conflicts;
}

}  // namespace

void add_memory_sessions(parsers::LoadOptions& load,
                         const std::vector<parsers::LabSession>& sessions) {
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    std::ostringstream text;
    parsers::write_manifest(text, sessions[i]);
    load.memory_manifests.push_back(parsers::MemoryFile{
        i == 0 ? std::string("session.toml") : "session-" + std::to_string(i + 1) + ".toml",
        text.str()});
  }
}

CheckResult check_inputs(parsers::LoadOptions load, const core::StudyStore* study,
                         const CheckPolicy& policy) {
  if (study != nullptr && !load.stored_instance) {
    load.stored_instance = [study](const std::string& id) { return study->load_instance(id); };
  }
  CheckResult result;
  result.batch = parsers::load_inputs(load);
  // Comparing with the study reads every stored run of the same key: only for a check.
  if (policy.conflicts) {
    result.run_states = run_states(result.batch, study);
    result.conflicts = add_conflicts(result, study, policy.replace);
  }
  result.acceptance = core::accept_import(result.batch.diagnostics, policy.lenient);
  return result;
}

bool same_run_content(const core::Run& a, const core::Run& b) {
  auto fields = [](const core::Run& r) {
    return std::tie(r.source, r.emulated, r.setup, r.strategy, r.parameter_kind, r.instance_id,
                    r.instance_hash, r.seed, r.run_index, r.duration_ms, r.status, r.discard_reason,
                    r.session_date, r.operator_name, r.notes, r.parameters);
  };
  if (fields(a) != fields(b) || a.robots.size() != b.robots.size() ||
      a.events.size() != b.events.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    if (a.robots[i].id != b.robots[i].id || a.robots[i].label != b.robots[i].label)
      return false;
  }
  auto sorted = [](std::vector<core::Event> events) {
    std::stable_sort(events.begin(), events.end(), [](const core::Event& x, const core::Event& y) {
      return std::tie(x.t_ms, x.robot) < std::tie(y.t_ms, y.robot);
    });
    return events;
  };
  const std::vector<core::Event> x = sorted(a.events);
  const std::vector<core::Event> y = sorted(b.events);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool values_equal =
        x[i].value == y[i].value || (std::isnan(x[i].value) && std::isnan(y[i].value));
    if (x[i].t_ms != y[i].t_ms || x[i].robot != y[i].robot || x[i].kind != y[i].kind ||
        !values_equal) {
      return false;
    }
  }
  return true;
}

std::vector<RunState> run_states(const core::ImportBatch& batch, const core::StudyStore* study) {
  std::vector<RunState> states(batch.runs.size(), RunState::new_run);
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < batch.runs.size(); ++i) {
    const core::Run& run = batch.runs[i];
    const std::string key = key_of(run);
    if (!seen.emplace(key, i).second) {
      states[i] = RunState::repeated;
    } else if (study != nullptr) {
      if (const std::optional<core::Run> stored = study->load_run(key))
        states[i] = same_run_content(run, *stored) ? RunState::unchanged : RunState::changed;
    }
  }
  return states;
}

}  // namespace preylab::usecases
