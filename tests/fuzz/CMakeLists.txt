# libFuzzer targets, one per parser plus the semantic layer (fuzz_semantic: parse -> validate ->
# write -> parse -> validate), built only with PREYLAB_FUZZ, i.e. the asan preset.
# Each parses the input; when it is accepted, writes it back and checks that the output parses
# too. Seed corpora: corpus/<name without fuzz_>/. scripts/test-asan.sh runs each briefly.
foreach(name instance simlog rcx manifest events_csv semantic)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE preylab_parsers)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  preylab_warnings(fuzz_${name})
endforeach()
