# SPDX-License-Identifier: MIT
# `cmake --install build --prefix P` and the Debian packages (CPack, cmake/packaging.cmake).
# Two components:
#   runtime: the tools in P/bin, the built-in eye model pack in P/share/gazebank/packs/builtin
#            (the tools find it from their own folder), README and licence in P/share/doc/gazebank;
#   dev:     the core, synth and tracker libraries (static) with their headers under
#            P/include/gazebank and a CMake package (find_package(gazebank), namespace gazebank::).
include(CMakePackageConfigHelpers)
set(GAZEBANK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gazebank)
set(GAZEBANK_INSTALL_PACKDIR ${CMAKE_INSTALL_DATADIR}/gazebank/packs/builtin)

install(TARGETS gazebank gazebank-synth gazebank-make-pack
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${CMAKE_BINARY_DIR}/packs/builtin/ DESTINATION ${GAZEBANK_INSTALL_PACKDIR}
        COMPONENT runtime)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright COMPONENT runtime)

install(TARGETS gazebank_core gazebank_synth gazebank_tracker EXPORT gazebankTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
foreach(layer core synth tracker)
  install(DIRECTORY ${layer}/ DESTINATION ${GAZEBANK_INSTALL_INCLUDEDIR}/${layer} COMPONENT dev
          FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE)
endforeach()
install(EXPORT gazebankTargets NAMESPACE gazebank:: DESTINATION ${GAZEBANK_INSTALL_CMAKEDIR}
        COMPONENT dev)
if(GAZEBANK_HAVE_INTERACTIVE_BUILT)
  set(GAZEBANK_SYNTH_USES_GLFW TRUE)
else()
  set(GAZEBANK_SYNTH_USES_GLFW FALSE)
endif()
configure_package_config_file(cmake/gazebankConfig.cmake.in
  ${CMAKE_BINARY_DIR}/gazebankConfig.cmake INSTALL_DESTINATION ${GAZEBANK_INSTALL_CMAKEDIR}
  PATH_VARS GAZEBANK_INSTALL_PACKDIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/gazebankConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/gazebankConfig.cmake ${CMAKE_BINARY_DIR}/gazebankConfigVersion.cmake
        DESTINATION ${GAZEBANK_INSTALL_CMAKEDIR} COMPONENT dev)
