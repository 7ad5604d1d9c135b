add_subdirectory(model)
add_subdirectory(campaign)

# What brake-sim and brake-plant print and plot, and the matrix on all cores.
find_package(Threads REQUIRED)
add_library(brake_report STATIC sim/report.cpp sim/svg_plot.cpp sim/heat_map_svg.cpp sim/matrix.cpp sim/campaign_report.cpp)
target_include_directories(brake_report PUBLIC sim)
target_link_libraries(brake_report PUBLIC brake_plant brake_campaign nlohmann_json::nlohmann_json Threads::Threads PRIVATE brake_warnings)
target_compile_definitions(brake_report PRIVATE BRAKE_SOURCE_PLANT_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(brake-sim sim/brake_sim.cpp)
target_link_libraries(brake-sim PRIVATE brake_report brake_warnings CLI11::CLI11)

add_executable(brake-plant realtime/brake_plant.cpp)
target_link_libraries(brake-plant PRIVATE brake_report brake_runtime brake_warnings CLI11::CLI11)

install(TARGETS brake-sim brake-plant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brake-gateway/scenarios FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY campaigns/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brake-gateway/campaigns FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY trains/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brake-gateway/trains FILES_MATCHING PATTERN "*.toml")
