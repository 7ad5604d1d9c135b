# The fuzz targets. With BRAKE_FUZZ (a clang build, scripts/fuzz) they are
# libFuzzer binaries; otherwise each is linked with replay_main.cpp into a
# test (label unit) that replays its seed corpus and its regressions: every
# crash found is kept in tests/fuzz/regressions/<target>/ and replayed forever.
foreach(target frame candump config scenario uds)
  if(BRAKE_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cpp)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target}_fuzz ${target}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${target}
             COMMAND ${target}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS unit)
  endif()
  target_link_libraries(${target}_fuzz PRIVATE brake_warnings)
endforeach()
target_link_libraries(frame_fuzz PRIVATE brake_gateway)
target_link_libraries(candump_fuzz PRIVATE brake_proto)
target_link_libraries(config_fuzz PRIVATE brake_config)
target_link_libraries(scenario_fuzz PRIVATE brake_plant)
target_link_libraries(uds_fuzz PRIVATE brake_diagnostics)
