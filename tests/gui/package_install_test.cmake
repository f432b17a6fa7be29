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

# 2b. Manual, completion, documents, copyright, and a clean description (one paragraph, no
#     stray ';' from a CMake list).
foreach(path usr/share/doc/preylab/copyright usr/share/doc/preylab/changelog.gz
        usr/share/doc/preylab/README.md usr/share/doc/preylab/docs/validation.md
        usr/share/doc/preylab/docs/formats.md
        usr/share/man/man1/preylab.1.gz usr/share/man/man1/preylab-validate.1.gz
        usr/share/man/man1/preylab-stats-friedman.1.gz usr/share/man/man1/preylab-gui.1.gz
        usr/share/bash-completion/completions/preylab usr/share/zsh/vendor-completions/_preylab
        usr/share/mime/packages/preylab.xml)
  string(REPLACE "." "\\." path_regex "${path}")
  expect_match("${contents}" "\\./${path_regex}\n" "packaged ${path}")
endforeach()
run(dpkg-deb --field ${debs} Description)
set(description "${run_output}")
if(description MATCHES ";")
  message(FATAL_ERROR "stray ';' in the package description:\n${description}")
endif()
expect_match("${description}" "Includes the preylab command-line tool" "extended description")
find_program(LINTIAN lintian)
if(LINTIAN)
  # Errors and warnings fail the test; informational tags are printed for the record.
  execute_process(COMMAND ${LINTIAN} --tag-display-limit 0 ${debs} OUTPUT_VARIABLE lintian_out
                  ERROR_VARIABLE lintian_err)
  message(STATUS "lintian:\n${lintian_out}${lintian_err}")
  if(lintian_out MATCHES "(^|\n)[EW]: ")
    message(FATAL_ERROR "lintian reports errors or warnings")
  endif()
else()
  message(STATUS "lintian not installed: package not linted")
endif()

# 3. Extract into a scratch root and run the packaged binaries.
run(dpkg -x ${debs} ${WORK_DIR}/root)
set(bin ${WORK_DIR}/root/usr/bin)
run(${bin}/preylab --version)
expect_match("${run_output}" "^preylab [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]+" "preylab --version")
run(${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen ${bin}/preylab-gui --version)
expect_match("${run_output}" "preylab-gui [0-9]+\\.[0-9]+\\.[0-9]+ \\(git" "preylab-gui --version")
file(READ ${WORK_DIR}/root/usr/share/applications/preylab.desktop desktop)
expect_match("${desktop}" "\nExec=preylab-gui" "desktop entry runs the GUI")
expect_match("${desktop}" "\nMimeType=application/x-preylab-study;\n" "desktop entry claims studies only")
# The MIME database accepts the study type (update-mime-database rejects invalid definitions).
find_program(UPDATE_MIME_DATABASE update-mime-database)
if(UPDATE_MIME_DATABASE)
  run(${UPDATE_MIME_DATABASE} ${WORK_DIR}/root/usr/share/mime)
  file(READ ${WORK_DIR}/root/usr/share/mime/types mime_types)
  expect_match("${mime_types}" "application/x-preylab-study" "registered MIME type")
endif()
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
# A study carries the application id the MIME magic looks for: "PRLB" at byte 68.
file(READ ${WORK_DIR}/data/study.db study_id OFFSET 68 LIMIT 4 HEX)
expect_match("${study_id}" "^50524c42$" "application id in the study header (MIME magic)")
# The packaged manual renders.
find_program(MAN man)
if(MAN)
  run(${CMAKE_COMMAND} -E env MANWIDTH=80 ${MAN} -l
      ${WORK_DIR}/root/usr/share/man/man1/preylab-import.1.gz)
  expect_match("${run_output}" "--manifest" "man preylab-import")
endif()
message(STATUS "package install test: ok")
