# One executable per tool; a tool joins the build once its folder has sources. Each tool's CMakeLists names
# exactly the layers and packages its files include (scripts/check-links.py checks it).
# --as-needed: a tool records only the shared libraries it calls, so one that links sea::io (whose design types
# bring sea::design and its NLopt onto the link line) but never reaches the tuning does not load libnlopt.
add_link_options(LINKER:--as-needed)
add_subdirectory(common)
foreach(tool sea-sim sea-chirp sea-identify sea-design sea-run sea-view)
  file(GLOB tool_sources ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/*.cpp)
  if(tool_sources)
    add_subdirectory(${tool})
  endif()
endforeach()
