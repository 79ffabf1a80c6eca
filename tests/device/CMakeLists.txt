sea_add_test_dir(device DEPS ${sea_test_deps_device})
# allocation_counter_support.cpp counts heap allocations at malloc (see there).
if(TARGET sea_device_tests)
  target_link_options(sea_device_tests PRIVATE -Wl,--wrap=malloc)
endif()
