find_package(GTest REQUIRED)
include(GoogleTest)

# The module rule: no Qt header below core/, stats/, parsers/, sim/, analysis/, calibration/,
# usecases/.
add_test(NAME qt_free_modules COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_qt_free.cmake)

# One folder per module under test; tests of Qt code carry the ctest label "qt" (the ASan lane
# excludes it). Fuzz targets live in fuzz/ and are built only with PREYLAB_FUZZ.
foreach(sub core parsers stats sim store analysis calibration usecases bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# Tests that need the preylab CLI or Qt (label them "cli" or "qt").
if(PREYLAB_BUILD_APP)
  foreach(sub app help report gui golden)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endif()
if(PREYLAB_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
