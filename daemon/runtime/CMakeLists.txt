# The thin shell's parts, shared by brake-gatewayd and brake-plant: the
# periodic timerfd loop, the CAN channel that survives its interface,
# real-time set-up, sd_notify and logging.
add_library(brake_runtime periodic_timer.cpp can_channel.cpp realtime.cpp notify.cpp logging.cpp)
target_include_directories(brake_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_runtime PUBLIC brake_socketcan Boost::headers spdlog::spdlog PkgConfig::SYSTEMD
                      PRIVATE brake_warnings)
target_compile_definitions(brake_runtime PUBLIC BOOST_ASIO_NO_DEPRECATED)

# Replaces the global operator new with a counting one (see alloc_counter.hpp).
add_library(brake_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(brake_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_alloc_counter PRIVATE brake_warnings)
