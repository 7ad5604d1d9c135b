# Man pages, each from one source: help2man from the program's --help and
# --version with the hand-written sections of PROGRAM.h2m, and the
# configuration file's page from the default configuration (config-page.sh).
# Compressed as Debian wants them; installed by cmake --install and the .deb.
find_program(HELP2MAN help2man REQUIRED)
find_program(GZIP gzip REQUIRED)

set(pages)
foreach(program_section IN ITEMS brake-gatewayd:8 brakectl:1 brake-sim:1 brake-plant:1)
  string(REPLACE ":" ";" parts ${program_section})
  list(GET parts 0 program)
  list(GET parts 1 section)
  set(page ${CMAKE_CURRENT_BINARY_DIR}/${program}.${section})
  add_custom_command(
    OUTPUT ${page}.gz
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section=${section}
            --include=${CMAKE_CURRENT_SOURCE_DIR}/${program}.h2m --output=${page} $<TARGET_FILE:${program}>
    COMMAND ${GZIP} -9nf ${page}
    DEPENDS ${program} ${CMAKE_CURRENT_SOURCE_DIR}/${program}.h2m
    VERBATIM)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
  list(APPEND pages ${page}.gz)
endforeach()

set(config_page ${CMAKE_CURRENT_BINARY_DIR}/brake-gateway.toml.5)
add_custom_command(
  OUTPUT ${config_page}.gz
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config-page.sh ${PROJECT_SOURCE_DIR}/systemd/brake-gateway.toml
          ${PROJECT_VERSION} > ${config_page}
  COMMAND ${GZIP} -9nf ${config_page}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config-page.sh ${PROJECT_SOURCE_DIR}/systemd/brake-gateway.toml
  VERBATIM)
install(FILES ${config_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
list(APPEND pages ${config_page}.gz)

add_custom_target(man_pages ALL DEPENDS ${pages})
