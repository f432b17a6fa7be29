#pragma once
// Importing inputs into a study (`preylab import`, the import wizard): read and check them
// (usecases/check_inputs.hpp), then write the accepted batch in one transaction. The study is
// opened once: the same connection answers the instance look-ups and takes the import.
#include <memory>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/study_store.hpp"
#include "parsers/load_inputs.hpp"
#include "usecases/check_inputs.hpp"

namespace preylab::usecases {

struct ImportOptions {
  std::string study;                          // created when missing
  parsers::LoadOptions load;                  // files, folders, manifests, stdin bytes
  std::vector<parsers::LabSession> sessions;  // lab sessions in memory (the wizard's form)
  bool lenient = false;                       // warnings are stored with the runs, not refused
  bool replace = false;                       // other content under an existing key replaces it
};

struct ImportOutcome {
  CheckResult check;  // every diagnostic of the inputs
  // Set when the check accepted the inputs and the store ran: its report and the open study,
  // or the store's refusal (errors; "store-failure" when the machine failed beneath it).
  std::optional<core::Expected<core::ImportReport>> stored;
  std::unique_ptr<core::StudyStore> store;  // the study after the import, open
  double read_and_parse_s = 0.0;
  double store_s = 0.0;
};

// Checks, then imports when the check accepts. An existing study that cannot be opened is a
// failure (its diagnostics); nothing is written unless the whole batch is accepted.
[[nodiscard]] core::Expected<ImportOutcome> import_inputs(ImportOptions options);

}  // namespace preylab::usecases
