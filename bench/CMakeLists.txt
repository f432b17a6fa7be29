# Benchmarks, one folder per module. Results and commands: docs/benchmarks.md.
foreach(sub parsers store stats sim analysis validation calibration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
