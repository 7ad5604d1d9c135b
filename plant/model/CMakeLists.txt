# The train model (the paper's test bench): pure C++, fixed step, seeded noise.
add_library(brake_plant brake_cylinder.cpp pulse_speed_sensor.cpp true_train.cpp can_bus_timing.cpp train_model.cpp scenario.cpp metrics.cpp train_bus.cpp lockstep.cpp)
target_include_directories(brake_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_plant PUBLIC brake_control brake_config brake_proto PRIVATE brake_gateway brake_warnings)
