add_subdirectory(fuzz)

# Unit tests (label unit): pure code, no CAN, fast.
add_executable(unit_tests
  unit/crc8_test.cpp unit/e2e_test.cpp unit/codec_test.cpp unit/candump_test.cpp unit/dbc_test.cpp
  unit/busload_test.cpp
  unit/beta_estimator_test.cpp unit/curve_test.cpp unit/controller_test.cpp
  unit/plant_test.cpp unit/true_train_test.cpp unit/campaign_test.cpp unit/can_bus_timing_test.cpp unit/supervision_test.cpp unit/holding_brake_test.cpp unit/gain_disturbance_estimator_test.cpp unit/reference_speed_test.cpp unit/speed_noise_test.cpp unit/gateway_test.cpp unit/gateway_config_test.cpp
  unit/dtc_test.cpp unit/fault_memory_test.cpp unit/fault_memory_file_test.cpp unit/fault_store_test.cpp unit/event_recorder_test.cpp unit/uds_server_test.cpp unit/redundancy_test.cpp)
target_link_libraries(unit_tests PRIVATE brake_proto brake_control brake_plant brake_campaign brake_gateway brake_config brake_diagnostics brake_diagnostics_io brake_alloc_counter brake_warnings GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE BRAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

# Scenario tests (label scenario): the paper's matrix in lockstep, regression bounds.
add_executable(scenario_tests scenario/adaptive_test.cpp scenario/matrix_test.cpp scenario/real_train_test.cpp scenario/supervision_test.cpp)
target_link_libraries(scenario_tests PRIVATE brake_plant brake_report brake_warnings GTest::gtest_main)
target_compile_definitions(scenario_tests PRIVATE BRAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scenario_tests PROPERTIES LABELS scenario)

# The VM harness itself: it boots its own VMs.
add_test(NAME vm_harness COMMAND ${PROJECT_SOURCE_DIR}/tests/vm/harness_test.sh)
set_tests_properties(vm_harness PROPERTIES LABELS vcan RESOURCE_LOCK vm TIMEOUT 400)

# vcan tests (label vcan): one VM boot runs a whole test binary.
add_executable(socketcan_vcan_tests vcan/socketcan_test.cpp)
target_link_libraries(socketcan_vcan_tests PRIVATE brake_socketcan brake_warnings GTest::gtest_main)
add_vcan_test(NAME socketcan_vcan COMMAND $<TARGET_FILE:socketcan_vcan_tests>)

# The product on vcan (label vcan): brake-gatewayd + brake-plant closing the
# loop, faults, sd_notify; and faults injected into the running pair.
function(add_system_vcan_test name source)
  add_executable(${name}_tests ${source})
  target_link_libraries(${name}_tests PRIVATE brake_socketcan brake_proto brake_warnings
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name}_tests PRIVATE
    BRAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BRAKE_GATEWAYD="$<TARGET_FILE:brake-gatewayd>" BRAKE_PLANT="$<TARGET_FILE:brake-plant>"
    BRAKE_SIM="$<TARGET_FILE:brake-sim>" BRAKECTL="$<TARGET_FILE:brakectl>")
  add_dependencies(${name}_tests brake-gatewayd brake-plant brake-sim brakectl)
  add_vcan_test(NAME ${name} COMMAND $<TARGET_FILE:${name}_tests> ${ARGN} TIMEOUT 600)
endfunction()
add_system_vcan_test(system_vcan vcan/system_test.cpp)
add_system_vcan_test(fault_injection_vcan vcan/fault_injection_test.cpp)
add_system_vcan_test(uds_vcan vcan/uds_test.cpp --gtest_filter=-*Flood*)
add_system_vcan_test(redundancy_vcan vcan/redundancy_test.cpp IFACES vcan0,vcan1)
# The flood on one CPU, where the guest's priorities alone decide what runs.
add_vcan_test(NAME uds_flood_vcan COMMAND $<TARGET_FILE:uds_vcan_tests> --gtest_filter=*Flood* TIMEOUT 300 CPUS 1)

# The systemd unit and the DEB package (label packaging).
add_test(NAME systemd_unit_and_package
         COMMAND ${PROJECT_SOURCE_DIR}/tests/systemd/unit_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 $<TARGET_FILE:brake-gatewayd>)
set_tests_properties(systemd_unit_and_package PROPERTIES LABELS packaging TIMEOUT 300 RESOURCE_LOCK package)

# The package under systemd as PID 1 in the VM (label systemd): the service as
# an operator meets it, and the closed loop on Debian's PREEMPT_RT kernel.
add_test(NAME systemd_service
         COMMAND ${PROJECT_SOURCE_DIR}/tests/systemd/vm_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/tests/systemd/service_checks.sh)
add_test(NAME systemd_rt_kernel
         COMMAND ${PROJECT_SOURCE_DIR}/tests/systemd/vm_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/tests/systemd/rt_kernel_checks.sh --kernel-package linux-image-rt-amd64)
set_tests_properties(systemd_service systemd_rt_kernel PROPERTIES LABELS systemd TIMEOUT 900 RESOURCE_LOCK "vm;package")

# brakectl's command line (label unit).
add_test(NAME brakectl_cli COMMAND ${PROJECT_SOURCE_DIR}/tests/proto/brakectl_test.sh $<TARGET_FILE:brakectl>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(brakectl_cli PROPERTIES LABELS unit)

# The generated blocks of docs/*.md against what the programs print now (label
# docs); alone, so that its 20 s on every core do not disturb the VM tests.
add_test(NAME docs_current COMMAND ${CMAKE_COMMAND} -E env BUILD_DIR=${PROJECT_BINARY_DIR}
                                   ${PROJECT_SOURCE_DIR}/scripts/docs --check)
set_tests_properties(docs_current PROPERTIES LABELS docs RUN_SERIAL TRUE TIMEOUT 300)
