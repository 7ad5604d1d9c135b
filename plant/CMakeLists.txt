add_subdirectory(model)

add_executable(brake-sim sim/brake_sim.cpp sim/svg_plot.cpp)
target_include_directories(brake-sim PRIVATE sim)
target_link_libraries(brake-sim PRIVATE brake_plant brake_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(brake-sim PRIVATE BRAKE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
install(TARGETS brake-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brake-gateway/scenarios FILES_MATCHING PATTERN "*.toml")
