# usecases: one function per thing a user does (select runs, analyze, validate, histogram,
# timeline, plan, export, import, check), taking typed options and returning typed results
# (core::Table, verdict structs, figure models). The CLI parses and prints, the desktop app
# shows, app/report renders.
# Dependency rule: usecases -> core, parsers, stats, sim, analysis, calibration; never Qt.
# app/ depends on it.
add_library(preylab_usecases)

# Run selection and counting: the one place runs are chosen by source, setup and strategy.
target_sources(preylab_usecases PRIVATE
  run_selection.cpp
  run_selection.hpp
)

# The study as the analysing use cases read it; a use case's failure.
target_sources(preylab_usecases PRIVATE
  study.cpp
  study.hpp
)

# analyze: the thesis' analysis of one source or both.
target_sources(preylab_usecases PRIVATE
  analyze.cpp
  analyze.hpp
)

# validate: the study's rules for a validation, the validation, the look recorded.
target_sources(preylab_usecases PRIVATE
  validate.cpp
  validate.hpp
)

# histogram: one setup's specialization histograms on the shared axis.
target_sources(preylab_usecases PRIVATE
  histogram.cpp
  histogram.hpp
)

# export: the runs, robots and events tables of the selected runs.
target_sources(preylab_usecases PRIVATE
  export.cpp
  export.hpp
)

target_link_libraries(preylab_usecases PUBLIC preylab_core preylab_parsers preylab_stats
  preylab_sim preylab_analysis preylab_calibration)
preylab_warnings(preylab_usecases)

# Import and check: inputs into a study, and every import rule without writing (preylab check,
# the import wizard's preview).
target_sources(preylab_usecases PRIVATE
  check_inputs.cpp
  check_inputs.hpp
  import_inputs.cpp
  import_inputs.hpp
)
