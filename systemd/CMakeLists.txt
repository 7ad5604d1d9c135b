# The service as installed: unit, its user, the default configuration.
install(FILES brake-gatewayd.service DESTINATION lib/systemd/system)
install(FILES brake-gateway.sysusers DESTINATION lib/sysusers.d RENAME brake-gateway.conf)
install(FILES brake-gateway.toml DESTINATION /etc/brake-gateway)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
