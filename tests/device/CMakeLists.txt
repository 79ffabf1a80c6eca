sea_add_test_dir(device DEPS ${sea_test_deps_device})
# allocation_counter_support.cpp (linked into both test programs, like every *_support.cpp) counts heap
# allocations at a wrapped malloc (see there).
foreach(exe sea_device_tests sea_device_e2e_tests)
  if(TARGET ${exe})
    target_link_options(${exe} PRIVATE -Wl,--wrap=malloc)
  endif()
endforeach()
