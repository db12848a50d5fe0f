# SPDX-License-Identifier: MIT
# The Python module: `import gazebank` (pybind11 + NumPy). The package is assembled in
# build/python/gazebank/ (the native _gazebank module beside the pure-Python files), so that
# PYTHONPATH=build/python finds it, and installed into GAZEBANK_PYTHON_INSTALL_DIR under the prefix
# (the .deb: /usr/lib/python3/dist-packages, on Debian's python3 path).
#
# It is built for Debian's python3 (/usr/bin/python3, where python3-numpy lives) unless
# -DPython_EXECUTABLE=... names another interpreter.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "the Python module is not built: it needs python3-dev and pybind11-dev "
                  "(scripts/setup installs them)")
  return()
endif()

set(GAZEBANK_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "where `cmake --install` puts the Python package, relative to the prefix")
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/gazebank)

pybind11_add_module(_gazebank MODULE NO_EXTRAS module.cpp convert.cpp tracker_binding.cpp
                    render_binding.cpp stream_binding.cpp)
target_link_libraries(_gazebank PRIVATE gazebank_tracker gazebank_synth gazebank_core
                      gazebank_warnings)
# Only PyInit__gazebank is exported: the static libraries' symbols stay inside the module.
set_target_properties(_gazebank PROPERTIES CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_options(_gazebank PRIVATE -Wl,--exclude-libs,ALL)
# pybind11 is header-only and heavy: parsed once for the module's files (as CLI11 for the CLIs).
target_precompile_headers(_gazebank PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h>
                          <pybind11/stl.h>)

# Where an installed package finds the tools' folder (bin/), from its own folder: the data
# (the built-in pack) is found from there as the tools find it.
file(RELATIVE_PATH GAZEBANK_PYTHON_BIN_REL
     ${CMAKE_INSTALL_PREFIX}/${GAZEBANK_PYTHON_INSTALL_DIR}/gazebank ${CMAKE_INSTALL_FULL_BINDIR})
configure_file(gazebank/_layout.py.in ${package_dir}/_layout.py @ONLY)

set(package_files __init__.py _gazebank.pyi py.typed)
set(copied)
foreach(f ${package_files})
  add_custom_command(OUTPUT ${package_dir}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/gazebank/${f}
                             ${package_dir}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gazebank/${f} VERBATIM)
  list(APPEND copied ${package_dir}/${f})
endforeach()
add_custom_target(python_package ALL DEPENDS ${copied})
add_dependencies(_gazebank python_package builtin_pack)

install(TARGETS _gazebank LIBRARY DESTINATION ${GAZEBANK_PYTHON_INSTALL_DIR}/gazebank
        COMPONENT runtime)
install(FILES ${copied} ${package_dir}/_layout.py
        DESTINATION ${GAZEBANK_PYTHON_INSTALL_DIR}/gazebank COMPONENT runtime)
set(GAZEBANK_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(GAZEBANK_PYTHON_BUILT ON PARENT_SCOPE)
math(EXPR next_minor "${Python_VERSION_MINOR} + 1")
set(GAZEBANK_PYTHON_DEB_DEPENDS
    "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${next_minor}), python3-numpy"
    PARENT_SCOPE)
