# Builds the Debian package from the build tree (cpack), checks its metadata, extracts it into a
# scratch root (dpkg -x: no root rights, nothing installed on the machine) and runs the packaged
# binaries: `preylab --version`, `preylab-gui --version`, and one headless export (a tiny
# simulated campaign imported into a study, then `preylab histogram` to SVG and PNG on the
# offscreen Qt platform).
# Inputs: -DBUILD_DIR=<build tree> -DWORK_DIR=<scratch folder> -DCPACK=<cpack executable>.
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected /${regex}/ in:\n${text}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/pkg ${WORK_DIR}/root ${WORK_DIR}/data)

# 1. The package.
run(${CPACK} -G DEB -B ${WORK_DIR}/pkg --config ${BUILD_DIR}/CPackConfig.cmake)
file(GLOB debs ${WORK_DIR}/pkg/*.deb)
list(LENGTH debs deb_count)
if(NOT deb_count EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${WORK_DIR}/pkg, found: ${debs}")
endif()
message(STATUS "package: ${debs}")

# 2. Its dependencies come from the binaries (shlibdeps) plus the Qt platform plugins.
run(dpkg-deb --field ${debs} Depends)
set(depends "${run_output}")
message(STATUS "Depends: ${depends}")
expect_match("${depends}" "qt6-qpa-plugins" "explicit dependency")
expect_match("${depends}" "libqt6widgets6" "shlibdeps of preylab-gui")
expect_match("${depends}" "libsqlite3-0" "shlibdeps of the study store")
expect_match("${depends}" "libc6" "shlibdeps")
run(dpkg-deb --contents ${debs})
set(contents "${run_output}")
expect_match("${contents}" "\\./usr/bin/preylab\n" "CLI on PATH")
expect_match("${contents}" "\\./usr/bin/preylab-gui\n" "GUI on PATH")
expect_match("${contents}" "\\./usr/share/applications/preylab\\.desktop" "desktop entry")
expect_match("${contents}" "\\./usr/share/icons/hicolor/scalable/apps/preylab\\.svg" "icon")

# 3. Extract into a scratch root and run the packaged binaries.
run(dpkg -x ${debs} ${WORK_DIR}/root)
set(bin ${WORK_DIR}/root/usr/bin)
run(${bin}/preylab --version)
expect_match("${run_output}" "^preylab [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]+" "preylab --version")
run(${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen ${bin}/preylab-gui --version)
expect_match("${run_output}" "preylab-gui [0-9]+\\.[0-9]+\\.[0-9]+ \\(git" "preylab-gui --version")
file(READ ${WORK_DIR}/root/usr/share/applications/preylab.desktop desktop)
expect_match("${desktop}" "\nExec=preylab-gui" "desktop entry runs the GUI")
find_program(DESKTOP_FILE_VALIDATE desktop-file-validate)
if(DESKTOP_FILE_VALIDATE)
  run(${DESKTOP_FILE_VALIDATE} ${WORK_DIR}/root/usr/share/applications/preylab.desktop)
endif()

# 4. One headless export with the packaged CLI: 2 robots, p = 0.01, two strategies, 2 runs of
#    10 minutes each, imported into a new study, then the specialization histogram.
run(${bin}/preylab simulate --sizes 2 --prey-probabilities 0.01 --strategies labella,li --runs 2
    --duration 600 --seed 7 --out ${WORK_DIR}/data/campaign --quiet)
run(${bin}/preylab import --study ${WORK_DIR}/data/study.db ${WORK_DIR}/data/campaign)
foreach(format svg png)
  run(${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen ${bin}/preylab histogram
      --study ${WORK_DIR}/data/study.db --setup 2x0.01 --out ${WORK_DIR}/data/histogram.${format})
  if(NOT EXISTS ${WORK_DIR}/data/histogram.${format})
    message(FATAL_ERROR "headless export wrote no histogram.${format}")
  endif()
endforeach()
file(READ ${WORK_DIR}/data/histogram.svg svg LIMIT 4000)
expect_match("${svg}" "<svg" "SVG export")
file(READ ${WORK_DIR}/data/histogram.png png_head LIMIT 8 HEX)
expect_match("${png_head}" "^89504e470d0a1a0a" "PNG signature")
message(STATUS "package install test: ok")
