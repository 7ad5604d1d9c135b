# The service as installed: unit, its user, the default configuration.
install(FILES brake-gatewayd.service DESTINATION lib/systemd/system)
install(FILES brake-gateway.sysusers DESTINATION lib/sysusers.d RENAME brake-gateway.conf)
install(FILES brake-gateway.toml DESTINATION /etc/brake-gateway)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian wants a native package's changelog compressed, reproducibly.
find_program(GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
                   COMMAND ${GZIP} -9nc ${CMAKE_CURRENT_SOURCE_DIR}/changelog > ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/changelog VERBATIM)
add_custom_target(debian_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
