# Configuration files: a TOML reader whose errors name file, line and key
# (also used by the plant's scenarios), and brake-gatewayd's configuration.
add_library(brake_config toml_reader.cpp gateway_config.cpp)
target_include_directories(brake_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_config PUBLIC brake_control brake_gateway tomlplusplus::tomlplusplus PRIVATE brake_warnings Boost::headers)
