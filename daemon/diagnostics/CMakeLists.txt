# Diagnostics: the fault memory (DTC records with ISO 14229 status and
# snapshots), its file format and the event recorder's window, all pure; and
# their I/O shells, the store and writer thread of the fault memory and the
# bus recorder thread (brake-gatewayd, brakectl and the tests).
add_library(brake_diagnostics fault_memory.cpp fault_memory_file.cpp event_recorder.cpp utc_text.cpp)
target_include_directories(brake_diagnostics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_diagnostics PUBLIC brake_control brake_proto PRIVATE brake_warnings Boost::headers)

find_package(Threads REQUIRED)
add_library(brake_diagnostics_io fault_store.cpp fault_writer.cpp bus_recorder.cpp)
target_link_libraries(brake_diagnostics_io PUBLIC brake_diagnostics brake_socketcan Threads::Threads PRIVATE brake_runtime brake_warnings)
