# End-to-end tests of `disnode run`: Python 3 scripts (standard library only) that start disnode
# processes and check their logs, the network and Wireshark's decoding. Each test process draws
# its own loopback multicast groups and ports (tests/integration/harness.py, OwnNetwork), so ctest
# may run them in parallel and two runs of the suite may share the machine. Exit 77 (skipped): loopback multicast does not work on this host, or the
# tshark capture is not run as root. Run one by hand with --keep to keep its logs:
#   python3 tests/integration/loopback_test.py --disnode build/bin/disnode --keep
set(integration_tests loopback loopback_identity tshark exercises flood bad_config restart stall
  log_failure sweep_live sweep_crowd hostile_input web web_browser web_load engagement)
# Under the sanitizers (scripts/sanitize) the tests that feed the node hostile or bad input, its
# failure paths and the seat's server run; the others (label release_only) drive the same code
# with well-formed input, as the unit tests under the sanitizers do, and would only add minutes:
# a browser, 10,000 entities, a sweep, tshark
set(release_only_tests loopback_identity tshark exercises stall sweep_live sweep_crowd web_browser
  web_load engagement)
# a sanitized program is two to three times slower
set(integration_timeout 120)
if(DISNODE_SANITIZE)
  set(integration_timeout 300)
endif()
foreach(test IN LISTS integration_tests)
  add_test(NAME integration.${test}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.py --disnode $<TARGET_FILE:disnode>)
  set(labels integration)
  if(test IN_LIST release_only_tests)
    list(APPEND labels release_only)
  endif()
  set_tests_properties(integration.${test} PROPERTIES
    TIMEOUT ${integration_timeout} SKIP_RETURN_CODE 77 LABELS "${labels}")
endforeach()

# The web seat in Firefox ESR too (web_browser_test.py drives Chromium by default); label
# `second_browser`: the server's side of it is the Chromium test's, so the sanitizer runs skip it
add_test(NAME integration.web_firefox
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/web_browser_test.py --disnode $<TARGET_FILE:disnode>
          --browser firefox)
set_tests_properties(integration.web_firefox PROPERTIES
  TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS "integration;second_browser")

# The node on a LAN: workstations as network namespaces of the test's own on one bridge, with
# addresses in 198.18.0.0/24 (netns.py), removed when the test ends. Label `lan`; skipped (77)
# when not root or when namespaces cannot be made.
set(lan_cases four partition slow_link late_joiner shared_host identity manage interest
  crossing)
foreach(case IN LISTS lan_cases)
  add_test(NAME integration.lan_${case}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/lan_test.py --disnode $<TARGET_FILE:disnode>
            --case ${case})
  set_tests_properties(integration.lan_${case} PROPERTIES
    TIMEOUT 150 SKIP_RETURN_CODE 77 LABELS "integration;lan")
endforeach()
# Two routed subnets with pimd between them; skipped (77) where the kernel cannot route IPv4
# multicast (CONFIG_IP_MROUTE off), as on the machines this project is built on
add_test(NAME integration.routed
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/routed_test.py --disnode $<TARGET_FILE:disnode>)
set_tests_properties(integration.routed PROPERTIES
  TIMEOUT 150 SKIP_RETURN_CODE 77 LABELS "integration;lan")
