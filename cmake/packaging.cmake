# Installation layout and the Debian package (cpack -G DEB in the build tree).
# `cmake --install` puts preylab and preylab-gui in <prefix>/bin, the desktop entry in
# share/applications and the icon in the hicolor theme. The package's dependencies come from
# the binaries (dpkg-shlibdeps) plus the Qt platform plugins, which no binary links but
# preylab-gui loads at run time. On Debian 12 the offscreen (headless export) and xcb plugins ship
# in libqt6gui6 and the others (vnc, ...) in qt6-qpa-plugins: both are named explicitly.
include(GNUInstallDirs)

if(TARGET preylab-gui)
  install(FILES ${CMAKE_SOURCE_DIR}/app/gui/resources/preylab.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${CMAKE_SOURCE_DIR}/app/gui/resources/preylab.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME preylab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "preylab")
set(CPACK_PACKAGE_CONTACT "preylab maintainers <maintainers@preylab.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "compare swarm-robotics foraging strategies and validate a simulator against real robots")
set(CPACK_PACKAGE_DESCRIPTION
    "preylab imports RCX robot logs and simulator logs into one study file, compares learning\n"
    "strategies with Friedman and paired permutation tests (Holm), validates the simulator\n"
    "against real runs and exports figures and reports. Includes the preylab CLI and the\n"
    "preylab-gui desktop application.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, libqt6gui6 (>= 6.4)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)
