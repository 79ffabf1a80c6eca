# Man pages for the six tools, made at build time by help2man from each tool's --help and --version, with
# the sections --help does not have (EXIT STATUS, FILES, ENVIRONMENT, SEE ALSO) from cmake/man/sea-toolchain.h2m.
# Output: <build>/man/man1/<tool>.1.gz (gzip -n, as Debian installs them), installed to share/man/man1.
# Without help2man (apt install help2man) the build goes on without man pages and says so.
find_program(SEA_HELP2MAN help2man)
find_program(SEA_GZIP gzip)
if(NOT SEA_HELP2MAN OR NOT SEA_GZIP)
  message(STATUS "help2man or gzip not found: no man pages")
  return()
endif()

set(sea_man_name_sea-sim "the virtual series elastic actuator on a pseudo-terminal")
set(sea_man_name_sea-chirp "excite the actuator with a chirp and log its response")
set(sea_man_name_sea-identify "fit the actuator's transfer function, with uncertainty, from a chirp log")
set(sea_man_name_sea-design "design the ISMC + DOB controller and predict the closed loop")
set(sea_man_name_sea-run "upload, verify and run the controller on the device and log it")
set(sea_man_name_sea-view "show a pipeline's plots, logs, model and controller as local web pages")
set(sea_man_include ${PROJECT_SOURCE_DIR}/cmake/man/sea-toolchain.h2m)
set(sea_man_dir ${PROJECT_BINARY_DIR}/man/man1)
set(sea_man_pages)
foreach(tool sea-sim sea-chirp sea-identify sea-design sea-run sea-view)
  if(NOT TARGET ${tool})
    continue()
  endif()
  add_custom_command(OUTPUT ${sea_man_dir}/${tool}.1.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${sea_man_dir}
    COMMAND ${SEA_HELP2MAN} --no-info --section=1 "--name=${sea_man_name_${tool}}"
      --include=${sea_man_include} --output=${sea_man_dir}/${tool}.1 $<TARGET_FILE:${tool}>
    COMMAND ${SEA_GZIP} -9nf ${sea_man_dir}/${tool}.1
    DEPENDS ${tool} ${sea_man_include}
    COMMENT "help2man: ${tool}.1"
    VERBATIM)
  list(APPEND sea_man_pages ${sea_man_dir}/${tool}.1.gz)
endforeach()
add_custom_target(sea_man_pages ALL DEPENDS ${sea_man_pages})
install(FILES ${sea_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
