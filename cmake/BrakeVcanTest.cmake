# add_vcan_test(NAME name COMMAND cmd [args...] [IFACES vcan0,vcan1] [TIMEOUT s] [CPUS n])
# registers a ctest test labelled `vcan` that runs COMMAND through
# tests/vm/run-in-vm: natively where the host has vcan, otherwise in the QEMU VM.
# VM tests hold the `vm` resource lock: two TCG VMs on two cores only slow each other.
function(add_vcan_test)
  cmake_parse_arguments(ARG "" "NAME;IFACES;TIMEOUT;CPUS" "COMMAND" ${ARGN})
  if(NOT ARG_IFACES)
    set(ARG_IFACES vcan0)
  endif()
  if(NOT ARG_CPUS)
    set(ARG_CPUS 2)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 240)
  endif()
  math(EXPR ctest_timeout "${ARG_TIMEOUT} + 120")  # room for boot and the harness
  add_test(NAME ${ARG_NAME}
           COMMAND ${PROJECT_SOURCE_DIR}/tests/vm/run-in-vm --ifaces ${ARG_IFACES} --cpus ${ARG_CPUS}
                   --timeout ${ARG_TIMEOUT} -- ${ARG_COMMAND})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS vcan RESOURCE_LOCK vm
                       TIMEOUT ${ctest_timeout})
endfunction()
