add_library(brake_proto
  src/catalogue.cpp src/codec.cpp src/crc8.cpp src/e2e.cpp src/dbc.cpp src/candump.cpp src/busload.cpp src/dtc.cpp src/uds.cpp)
target_include_directories(brake_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenSSL's HMAC-SHA-256 for UDS SecurityAccess keys.
find_package(OpenSSL REQUIRED)
target_link_libraries(brake_proto PRIVATE brake_warnings OpenSSL::Crypto)

add_executable(brakectl brakectl/main.cpp brakectl/events.cpp brakectl/fault_report.cpp brakectl/monitor.cpp
               brakectl/uds_tester.cpp)
target_link_libraries(brakectl PRIVATE brake_proto brake_diagnostics brake_config brake_socketcan brake_warnings
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS brakectl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES brake.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/brake-gateway)
