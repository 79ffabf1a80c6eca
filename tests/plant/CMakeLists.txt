sea_add_test_dir(plant DEPS ${sea_test_deps_plant})
# plant_friction_test.cpp proves a step allocates nothing with the device tests' allocation counter (a wrapped
# malloc: see tests/device/allocation_counter_support.cpp).
foreach(exe sea_plant_tests sea_plant_e2e_tests)
  if(TARGET ${exe})
    target_sources(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/tests/device/allocation_counter_support.cpp)
    target_link_options(${exe} PRIVATE -Wl,--wrap=malloc)
  endif()
endforeach()
