# SPDX-License-Identifier: MIT
# Debian packages with CPack (`cpack -G DEB` in the build folder, or scripts/package for a
# portable release build): gazebank_<version>_<arch>.deb (the tools and the built-in pack) and
# gazebank-dev_<version>_<arch>.deb (libraries, headers, CMake package). The runtime package's
# shared-library dependencies are computed by dpkg-shlibdeps; the data it needs at run time
# (dlib's landmark model, the HDR panoramas, Mesa's EGL for headless rendering) are named here.
set(CPACK_PACKAGE_NAME gazebank)
set(CPACK_PACKAGE_VENDOR "the gazebank developers")
set(CPACK_PACKAGE_CONTACT "the gazebank developers <gazebank-maintainers@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "synthetic eye images (UnityEyes re-implemented) and a real-time webcam gaze tracker")
set(CPACK_PACKAGE_DESCRIPTION
    "gazebank renders UnityEyes-style synthetic eye regions headless with OpenGL on EGL, builds \
banks of aligned eye crops from them, and tracks gaze in webcam video, video files and image \
folders by nearest-neighbour matching against a bank (exact SIMD, FLANN or FAISS).")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME gazebank)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "libdlib-data, blender-data, libegl-mesa0, libgl1-mesa-dri")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "ffmpeg")
if(GAZEBANK_PYTHON_BUILT)
  # The Python module (python/): its interpreter's minor version (the module's ABI tag) and NumPy;
  # read_frames and the examples use OpenCV's binding.
  string(APPEND CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS ", ${GAZEBANK_PYTHON_DEB_DEPENDS}")
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "ffmpeg, python3-opencv")
endif()
set(CPACK_DEBIAN_DEV_PACKAGE_NAME gazebank-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "gazebank (= ${CPACK_PACKAGE_VERSION}), libopencv-dev, libglm-dev, nlohmann-json3-dev, \
libspdlog-dev, libfmt-dev, libegl-dev, libgl-dev, libdlib-dev, libfaiss-dev, libssl-dev, libxxhash-dev, cppzmq-dev, libzmq3-dev, \
liblz4-dev, libglfw3-dev")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "The gazebank core, synth and tracker libraries (static), their headers and the CMake \
package for find_package(gazebank).")
include(CPack)
