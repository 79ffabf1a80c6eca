# The tools' shared plumbing (ARCHITECTURE.md: apps/common/): the stderr lines and flag parse, the gnuplot
# runner, how a device activity ended and its log (activity, device_log). Header-only parts (exit codes and
# the mapping onto them, default config paths, the link summary) are compiled into the tool that includes them.
add_library(sea_apps_common STATIC tool.cpp gnuplot.cpp activity.cpp device_log.cpp)
add_library(sea::apps_common ALIAS sea_apps_common)
target_include_directories(sea_apps_common PUBLIC ${PROJECT_SOURCE_DIR}/apps PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sea_apps_common PUBLIC CLI11::CLI11 sea::device sea::io sea::link PRIVATE sea::warnings)
