# The tools' shared plumbing (ARCHITECTURE.md: apps/common/): the stderr lines and flag parse, the gnuplot
# runner, the one mapping from every layer's error kind to the exit code (failure: so it links every layer whose
# error it maps), how a device activity ended and its log (activity, device_log). Header-only parts (exit codes,
# default config paths, the link summary) are compiled into the tool that includes them.
add_library(sea_apps_common STATIC tool.cpp gnuplot.cpp activity.cpp device_log.cpp failure.cpp)
add_library(sea::apps_common ALIAS sea_apps_common)
target_include_directories(sea_apps_common PUBLIC ${PROJECT_SOURCE_DIR}/apps PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sea_apps_common PUBLIC CLI11::CLI11 sea::device sea::lti sea::plant sea::design sea::identify sea::sim sea::io sea::link PRIVATE sea::warnings)
