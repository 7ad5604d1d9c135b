# The fault memory: DTC records with ISO 14229 status and snapshots (pure),
# its file format (pure), and the store and writer thread that keep it in the
# state directory (I/O, used by brake-gatewayd and brakectl).
add_library(brake_diagnostics fault_memory.cpp fault_memory_file.cpp)
target_include_directories(brake_diagnostics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_diagnostics PUBLIC brake_control brake_proto PRIVATE brake_warnings Boost::headers)

find_package(Threads REQUIRED)
add_library(brake_fault_store fault_store.cpp fault_writer.cpp)
target_link_libraries(brake_fault_store PUBLIC brake_diagnostics Threads::Threads PRIVATE brake_warnings)
