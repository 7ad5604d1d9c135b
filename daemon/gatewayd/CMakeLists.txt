add_executable(brake-gatewayd main.cpp gateway_service.cpp)
target_link_libraries(brake-gatewayd PRIVATE brake_gateway brake_config brake_runtime brake_alloc_counter brake_diagnostics_io
                      brake_warnings CLI11::CLI11)
install(TARGETS brake-gatewayd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
