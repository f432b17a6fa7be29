# Build step: compresses the generated man pages and the changelog as Debian policy asks
# (gzip -9n: best compression, no name or time stamp, so the package is reproducible).
# Inputs: -DMAN_DIR=<folder of *.1> [-DEXTRA_PAGES=a.1;b.1] -DCHANGELOG=<file> -DCHANGELOG_GZ=<out>
find_program(GZIP gzip REQUIRED)
foreach(page IN LISTS EXTRA_PAGES)
  file(COPY ${page} DESTINATION ${MAN_DIR})
endforeach()
file(GLOB pages ${MAN_DIR}/*.1)
foreach(page IN LISTS pages)
  execute_process(COMMAND ${GZIP} -9nf ${page} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gzip failed on ${page}")
  endif()
endforeach()
execute_process(COMMAND ${GZIP} -9nc ${CHANGELOG} OUTPUT_FILE ${CHANGELOG_GZ} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip failed on ${CHANGELOG}")
endif()
