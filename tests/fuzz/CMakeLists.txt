# libFuzzer targets (clang only; scripts/fuzz configures a clang build with
# -DBRAKE_FUZZ=ON and the sanitizers). Seed corpora: tests/fuzz/corpus/<target>/.
foreach(target frame candump config scenario)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target}_fuzz PRIVATE brake_warnings)
endforeach()
target_link_libraries(frame_fuzz PRIVATE brake_gateway)
target_link_libraries(candump_fuzz PRIVATE brake_proto)
target_link_libraries(config_fuzz PRIVATE brake_config)
target_link_libraries(scenario_fuzz PRIVATE brake_plant)
