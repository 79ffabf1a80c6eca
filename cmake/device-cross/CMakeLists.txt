# Cross-build of the device core alone, for a Cortex-M4F (configure with -DCMAKE_TOOLCHAIN_FILE=../arm-none-eabi.cmake).
# It compiles exactly the sources of the host's sea_device target, with -Werror, and fails if any of them
# needs exceptions, RTTI or a header the MCU's newlib does not have. sea_device_firmware links the library into a
# minimal image (firmware_main.cpp; newlib-nano, no OS, unused sections dropped) to measure flash and RAM.
cmake_minimum_required(VERSION 3.25)
project(sea_device_cross LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(sea_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(GLOB device_sources CONFIGURE_DEPENDS ${sea_root}/src/sea/device/*.cpp)
add_library(sea_device_mcu STATIC ${device_sources})
target_include_directories(sea_device_mcu PUBLIC ${sea_root}/src)
target_compile_options(sea_device_mcu PRIVATE -Os -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wdouble-promotion -Werror -ffunction-sections -fdata-sections)

add_executable(sea_device_firmware firmware_main.cpp)
target_compile_options(sea_device_firmware PRIVATE -Os -Wall -Wextra -Werror -ffunction-sections
  -fdata-sections)
target_link_libraries(sea_device_firmware PRIVATE sea_device_mcu)
target_link_options(sea_device_firmware PRIVATE -specs=nano.specs -specs=nosys.specs -Wl,--gc-sections)
