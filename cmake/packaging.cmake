# Installation layout and the Debian package (cpack -G DEB in the build tree).
# `cmake --install` puts preylab and preylab-gui in <prefix>/bin, the desktop entry in
# share/applications and the icon in the hicolor theme. The package's dependencies come from
# the binaries (dpkg-shlibdeps) plus the Qt platform plugins, which no binary links but
# preylab-gui loads at run time. On Debian 12 the offscreen (headless export) and xcb plugins ship
# in libqt6gui6 and the others (vnc, ...) in qt6-qpa-plugins: both are named explicitly.
include(GNUInstallDirs)

# The manual, completions, documents and the Debian copyright file (see app/CMakeLists.txt for
# the generated part). Studies get a MIME type of their own, recognised by the application id
# in the SQLite header (packaging/preylab-study.xml), so the desktop entry claims no other file.
if(TARGET preylab_manual)
  install(DIRECTORY ${PREYLAB_GENERATED}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
          FILES_MATCHING PATTERN "*.1.gz")
  install(FILES ${PREYLAB_GENERATED}/completions/preylab
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
  install(FILES ${PREYLAB_GENERATED}/completions/_preylab
          DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/vendor-completions)
  install(FILES ${PREYLAB_GENERATED}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
install(FILES ${CMAKE_SOURCE_DIR}/packaging/copyright ${CMAKE_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.svg")

if(TARGET preylab-gui)
  install(FILES ${CMAKE_SOURCE_DIR}/app/gui/resources/preylab.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${CMAKE_SOURCE_DIR}/app/gui/resources/preylab.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES ${CMAKE_SOURCE_DIR}/packaging/preylab-study.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME preylab.xml)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME preylab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "preylab")
set(CPACK_PACKAGE_CONTACT "preylab maintainers <maintainers@preylab.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "swarm-robotics foraging studies: strategy comparison and simulator validation")
# One string: a CMake list here would put ';' into the package description.
set(CPACK_PACKAGE_DESCRIPTION
    "preylab imports RCX robot logs and simulator logs into one study file,
compares learning strategies with Friedman and paired permutation tests
(Holm), validates the simulator against real runs and exports figures and
reports. Includes the preylab command-line tool and the preylab-gui desktop
application.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, libqt6gui6 (>= 6.4)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)
