# parsers: RCX downloads, simulator logs, instances, lab-session manifests -> core model. No Qt.
add_library(preylab_parsers STATIC
  detect_format.cpp
  events_csv_format.cpp
  instance_format.cpp
  load_inputs.cpp
  manifest_format.cpp
  rcx_format.cpp
  simlog_format.cpp
  text_input.cpp
)
target_link_libraries(preylab_parsers PUBLIC preylab_core PRIVATE PkgConfig::tomlplusplus)
preylab_warnings(preylab_parsers)
# Coverage feedback for the libFuzzer targets in tests/fuzz/ (asan preset only).
if(PREYLAB_FUZZ)
  target_compile_options(preylab_parsers PRIVATE -fsanitize=fuzzer-no-link)
endif()
