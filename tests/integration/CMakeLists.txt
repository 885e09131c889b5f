# End-to-end tests of `disnode run`: Python 3 scripts (standard library only) that start disnode
# processes and check their logs, the network and Wireshark's decoding. Each test uses its own
# loopback multicast group and port (tests/integration/harness.py, PORTS), so ctest may run
# them in parallel. Exit 77 (skipped): loopback multicast does not work on this host, or the
# tshark capture is not run as root. Run one by hand with --keep to keep its logs:
#   python3 tests/integration/loopback_test.py --disnode build/bin/disnode --keep
set(integration_tests loopback tshark exercises flood bad_config restart hostile_input)
foreach(test IN LISTS integration_tests)
  add_test(NAME integration.${test}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.py --disnode $<TARGET_FILE:disnode>)
  set_tests_properties(integration.${test} PROPERTIES
    TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS integration)
endforeach()
