# Diagnostics: the fault memory (DTC records with ISO 14229 status and
# snapshots), its file format, the event recorder's window and the UDS server,
# all pure; and their I/O shells, the store and writer thread of the fault
# memory, the bus recorder thread and the UDS thread on its ISO-TP socket
# (brake-gatewayd, brakectl and the tests).
add_library(brake_diagnostics fault_memory.cpp fault_memory_file.cpp event_recorder.cpp utc_text.cpp uds_server.cpp)
target_include_directories(brake_diagnostics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_diagnostics PUBLIC brake_control brake_proto PRIVATE brake_warnings Boost::headers)

find_package(Threads REQUIRED)
add_library(brake_diagnostics_io fault_store.cpp fault_writer.cpp bus_recorder.cpp uds_service.cpp)
target_link_libraries(brake_diagnostics_io PUBLIC brake_diagnostics brake_socketcan brake_runtime Threads::Threads
                      PRIVATE brake_warnings)
