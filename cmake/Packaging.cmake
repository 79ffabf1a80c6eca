# Installing sea-toolchain, its CMake package, and the Debian packages CPack makes of it.
#
# Two install components, one .deb each (`cpack -G DEB` in a build folder; scripts/package.sh does it all):
#   tools -> sea-toolchain_<version>_<arch>.deb: the five tools, configs/ and firmware images in
#            share/sea-toolchain/, man pages, bash completion. Depends: computed by dpkg-shlibdeps.
#   dev   -> sea-toolchain-dev_<version>_<arch>.deb: headers, the static libraries and the CMake package
#            (find_package(sea_toolchain) gives sea::lti ... sea::io and sea_toolchain_CONFIGS_DIR).
#   python -> python3-sea-toolchain_<version>_<arch>.deb (when SEA_PYTHON builds apps/python): the
#            sea_toolchain package in /usr/lib/python3/dist-packages/ (Debian's Python policy: one directory
#            for every python3 version, the extension named for its ABI, _core.cpython-3XX-<triplet>.so).
# Install rules that name no component belong to `tools` (CMAKE_INSTALL_DEFAULT_COMPONENT_NAME, set in the
# top-level CMakeLists.txt before the subdirectories).
#
# Firmware: SEA_FIRMWARE_IMAGES lists image files a firmware build produced (e.g. the .bin/.hex of
# firmware/stm32f405/); each is installed to share/sea-toolchain/firmware/, so it ships in the .deb:
#   cmake -B build/ci -DSEA_FIRMWARE_IMAGES="/path/sea-stm32f405.bin;/path/sea-stm32f405.hex"
# (scripts/package.sh passes $SEA_FIRMWARE_IMAGES through). Empty (the default): no firmware is shipped.
include(CMakePackageConfigHelpers)

set(SEA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sea_toolchain)
set(SEA_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/sea-toolchain)
set(SEA_CONFIGS_INSTALL_DIR ${SEA_DATA_INSTALL_DIR}/configs)

# ---- tools ----------------------------------------------------------------------------------------------
install(DIRECTORY configs/ DESTINATION ${SEA_CONFIGS_INSTALL_DIR} COMPONENT tools)
# Bash completion: bash-completion loads completions/<command> on first use, so the one script is
# installed under each tool's name.
foreach(tool sea-sim sea-chirp sea-identify sea-design sea-run sea-view)
  install(FILES scripts/completion/sea-toolchain.bash
    DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${tool} COMPONENT tools)
endforeach()
set(SEA_FIRMWARE_IMAGES "" CACHE STRING
  "firmware image files to install to share/sea-toolchain/firmware/ (a ;-list; empty: none)")
foreach(image IN LISTS SEA_FIRMWARE_IMAGES)
  if(NOT IS_ABSOLUTE "${image}")
    message(FATAL_ERROR "SEA_FIRMWARE_IMAGES: '${image}' is not an absolute path")
  endif()
  install(FILES "${image}" DESTINATION ${SEA_DATA_INSTALL_DIR}/firmware COMPONENT tools)
endforeach()

# ---- dev: headers, libraries, the CMake package ---------------------------------------------------------
install(DIRECTORY src/sea DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/sea/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sea
  COMPONENT dev)
install(EXPORT sea_toolchain_targets NAMESPACE sea:: DESTINATION ${SEA_CMAKE_INSTALL_DIR} COMPONENT dev)
configure_package_config_file(cmake/sea_toolchainConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/sea_toolchainConfig.cmake
  INSTALL_DESTINATION ${SEA_CMAKE_INSTALL_DIR}
  PATH_VARS SEA_CONFIGS_INSTALL_DIR)
# 0.x.y: every 0.* release accepts a request for any other 0.* (SameMajorVersion); 1.0 will start over.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/sea_toolchainConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/sea_toolchainConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/sea_toolchainConfigVersion.cmake
  DESTINATION ${SEA_CMAKE_INSTALL_DIR} COMPONENT dev)

# ---- Debian packages ------------------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sea-toolchain)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "sea-toolchain developers <sea-toolchain@localhost>")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME sea-toolchain)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SHLIBDEPS ON)
# gnuplot: the --plot* PNGs; libjs-chart.js: the plots of the web view (--view, sea-view), read from its Debian path.
set(CPACK_DEBIAN_TOOLS_PACKAGE_RECOMMENDS "bash-completion, gnuplot-nox | gnuplot, libjs-chart.js")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME sea-toolchain-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# The static libraries' link interfaces name these (sea_toolchainConfig.cmake finds them).
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "sea-toolchain (= ${PROJECT_VERSION}), libeigen3-dev (>= 3.4), \
libceres-dev, libnlopt-dev, nlohmann-json3-dev (>= 3.10)")
# Each package's Description: the summary line, then the long text (no CPACK_PACKAGE_DESCRIPTION_SUMMARY:
# CPack would put that one summary above both).
set(CPACK_DEBIAN_TOOLS_DESCRIPTION "series elastic actuator toolchain: chirp, identify, ISMC+DOB design, run
From a bench series elastic actuator to robust closed-loop force control: sea-chirp excites the actuator \
and logs its response, sea-identify fits its transfer function with uncertainty, sea-design designs an integral \
sliding mode controller with a disturbance observer and predicts the loop, sea-run uploads and runs it on the \
device, sea-sim is a virtual actuator on a pseudo-terminal that runs the same device core, and sea-view \
shows the reports as local web pages (sea-chirp and sea-run --view show the running actuator live).")
set(CPACK_DEBIAN_DEV_DESCRIPTION "series elastic actuator toolchain: headers, libraries, CMake package
The sea-toolchain libraries (sea::device, sea::lti, sea::plant, sea::identify, sea::design, sea::sim, \
sea::link, sea::io) as static libraries with their headers, for find_package(sea_toolchain).")
if(TARGET sea_python_core)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-sea-toolchain)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  # The extension is built for one Python ABI (python3.X); the configs it finds are the tools' package's.
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= ${SEA_PYTHON_ABI}), python3 (<< ${SEA_PYTHON_ABI_NEXT}), \
python3-numpy, sea-toolchain (= ${PROJECT_VERSION})")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-matplotlib")  # the examples plot with it
  set(CPACK_DEBIAN_PYTHON_DESCRIPTION "series elastic actuator toolchain: Python package
The sea-toolchain libraries as the Python package sea_toolchain: read_log, identify (sea-identify), design \
(sea-design) and Device (sea-chirp and sea-run on a port, a sea-sim PTY or the in-process virtual SEA), with \
numpy arrays, the tools' results to the last digit and their errors as exceptions.")
endif()
include(CPack)
