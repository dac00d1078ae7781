# cmake --install: the pure libraries and their headers with a CMake package (find_package(Quell))
# and a pkg-config file (quell.pc), the commands, the launch's files and the docs; CPack makes a
# .deb of it (docs/architecture.md "Install").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(quell_base PROPERTIES EXPORT_NAME base)
set_target_properties(quell_motion PROPERTIES EXPORT_NAME motion)
set_target_properties(quell_impulses PROPERTIES EXPORT_NAME shaper)
set_target_properties(quell_learner PROPERTIES EXPORT_NAME learner)
# quell_warnings: only the build's own warning flags, in the set because the static libraries
# name it as a link-only dependency; it carries nothing to a consumer.
install(TARGETS quell_base quell_motion quell_impulses quell_learner quell_warnings EXPORT QuellTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(room base motion shaper learner)
  # version.hpp: the commands' (its source is generated, not installed).
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/components/${room}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN version.hpp EXCLUDE)
endforeach()
install(EXPORT QuellTargets NAMESPACE Quell:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quell)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/QuellConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/QuellConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quell)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/QuellConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/QuellConfig.cmake ${PROJECT_BINARY_DIR}/QuellConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quell)
# quell.pc finds its prefix from where it lies (${pcfiledir}): any --prefix or DESTDIR.
file(RELATIVE_PATH QUELL_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(${PROJECT_SOURCE_DIR}/cmake/quell.pc.in ${PROJECT_BINARY_DIR}/quell.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/quell.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The commands (quell-launch, quell-learn, quell-report) in bin; the nodes quell-launch starts
# in libexec/quell, off the user's PATH; the launch's files in share/quell: where
# quell/app/resources.hpp finds them from bin (the top level's QUELL_*_FROM_BIN). The installed
# default.toml writes out/ in the working directory, not beside itself.
install(TARGETS quell-launch quell-learn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS quell-plant quell-servo quell-shaper quell-accel quell-learner
        RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/quell)
# The report: its Python in share/quell/report, run by bin/quell-report.
set(QUELL_REPORT_DIR "$here/${QUELL_DATA_FROM_BIN}/report")
configure_file(${PROJECT_SOURCE_DIR}/apps/quell-report/quell-report.in ${PROJECT_BINARY_DIR}/installed/quell-report @ONLY)
install(PROGRAMS ${PROJECT_BINARY_DIR}/installed/quell-report DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/apps/quell-report/main.py ${PROJECT_SOURCE_DIR}/apps/quell-report/outputs.py
              ${PROJECT_SOURCE_DIR}/apps/quell-report/figures.py ${PROJECT_SOURCE_DIR}/apps/quell-report/markdown.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/quell/report)
file(READ ${PROJECT_SOURCE_DIR}/deploy/default.toml quell_default_toml)
string(REGEX REPLACE "\nout = \"[^\"]*\"" "\nout = \"\"" quell_installed_toml "${quell_default_toml}")
if(quell_installed_toml STREQUAL quell_default_toml)
  message(FATAL_ERROR "deploy/default.toml: no line 'out = \"...\"' to replace for the installed copy")
endif()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/installed/default.toml CONTENT "${quell_installed_toml}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/default.toml)
install(FILES ${PROJECT_BINARY_DIR}/installed/default.toml
              ${PROJECT_SOURCE_DIR}/deploy/plant.toml ${PROJECT_SOURCE_DIR}/deploy/servo.toml
              ${PROJECT_SOURCE_DIR}/deploy/accel.toml ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml
              ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-multihost.xml ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-security.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/quell)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/security/make-credentials DESTINATION ${CMAKE_INSTALL_DATADIR}/quell/security)

install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME quell)
set(CPACK_PACKAGE_VENDOR "Quell")
set(CPACK_PACKAGE_CONTACT "Quell developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The libraries' consumers compile against these headers; the report every launch draws (unless
# --no-plots) needs Debian's matplotlib and scipy.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libnlopt-dev, libfftw3-dev, libtomlplusplus-dev, libssl-dev, libcli11-dev, python3-matplotlib, python3-scipy")
# --secure's credentials (deploy/security/make-credentials).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openssl")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
