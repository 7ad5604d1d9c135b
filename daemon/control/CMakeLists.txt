# The braking-force management core: pure C++, no I/O, no clocks, no globals.
add_library(brake_control curve.cpp beta_estimator.cpp gain_disturbance_estimator.cpp reference_speed.cpp wheel_calibration.cpp speed_noise.cpp supervision.cpp holding_brake.cpp train_config.cpp brake_force.cpp controller.cpp)
target_include_directories(brake_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_control PUBLIC Eigen3::Eigen PRIVATE brake_warnings)
