# One period of the gateway (frames in, E2E and timeouts, control step, frames
# out): pure C++, shared by brake-gatewayd and brake-sim.
add_library(brake_gateway input_image.cpp health.cpp redundancy.cpp gateway.cpp)
target_include_directories(brake_gateway PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_gateway PUBLIC brake_control brake_proto PRIVATE brake_warnings)
