find_package(GTest REQUIRED)
include(GoogleTest)
if(DISNODE_CORE_ONLY)
  set(DISNODE_BENCHMARKS OFF)
endif()
if(DISNODE_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# tests/<lib>/*_test.cpp -> build/bin/<lib>_test, one executable per library, run by ctest;
# tests/node/<room>/*_test.cpp all in node_test
function(disnode_test lib)
  set(glob GLOB)
  if(lib STREQUAL "node")
    set(glob GLOB_RECURSE)
  endif()
  file(${glob} sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${lib}_test ${sources})
  target_link_libraries(${lib}_test PRIVATE disnode::${lib} GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_definitions(${lib}_test PRIVATE
    DISNODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DISNODE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  # under ASan the tests' own code is compiled without optimisation (-O0 after the build type's
  # -O1): it is checked all the same, and compiles in 40 % less time. Not render_test's, whose
  # pixel loops are its work (four times slower at -O0), and not under TSan, which instruments
  # every access of unoptimised code (render_test ran minutes instead of seconds)
  if(DISNODE_SANITIZE AND NOT DISNODE_SANITIZE STREQUAL "thread" AND NOT lib STREQUAL "render")
    target_compile_options(${lib}_test PRIVATE -O0)
  endif()
  gtest_discover_tests(${lib}_test DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()

# tests/bench/<lib>/*.cpp -> build/bin/bench_<lib>; run by scripts/bench, never by ctest
function(disnode_bench lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/${lib}/*.cpp)
  if(sources)
    add_executable(bench_${lib} ${sources})
    target_link_libraries(bench_${lib} PRIVATE disnode::${lib} benchmark::benchmark_main ${ARGN})
    target_compile_definitions(bench_${lib} PRIVATE DISNODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

set(libs pdu dynamics config)
if(NOT DISNODE_CORE_ONLY)
  list(APPEND libs dis render node)
endif()
foreach(lib IN LISTS libs)
  disnode_test(${lib})
  if(DISNODE_BENCHMARKS)
    disnode_bench(${lib})
  endif()
endforeach()
if(NOT DISNODE_CORE_ONLY)
  # the node's tests capture its log and read its pcaps themselves
  # and test every room of node/, the command line's included
  target_link_libraries(node_test PRIVATE disnode::cli spdlog::spdlog PkgConfig::PCAP)
  if(DISNODE_BENCHMARKS)
    target_link_libraries(bench_node PRIVATE disnode::sweep disnode::web spdlog::spdlog)
  endif()
endif()

# the stored-hash flights on every CPU variant (tests/dynamics/flight_hashes.txt); not under the
# sanitizers, which change no bits and would only build the kernel four times more
if(NOT DISNODE_SANITIZE)
  add_subdirectory(dynamics/flight_csv)
endif()
# bench_dynamics_x86-64-v3: the dynamics benchmarks on the AVX2 clone of the kernel, whatever the
# CPU has beyond it (flight_csv's objects of that clone come before the library's archive)
if(DISNODE_BENCHMARKS AND TARGET flight_kernel_x86-64-v3)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/dynamics/*.cpp)
  add_executable(bench_dynamics_x86-64-v3 ${sources} $<TARGET_OBJECTS:flight_kernel_x86-64-v3>)
  target_link_libraries(bench_dynamics_x86-64-v3 PRIVATE disnode::dynamics
    benchmark::benchmark_main)
  target_compile_definitions(bench_dynamics_x86-64-v3 PRIVATE
    DISNODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DISNODE_BENCH_KERNEL_ARCH="x86-64-v3")
endif()
if(DISNODE_CORE_ONLY)
  return()
endif()

# the scripts a person runs: scripts/setup on a machine without its packages (stand-ins for
# dpkg-query, apt-get, sudo and id)
add_test(NAME scripts.setup COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/setup_test.py)
set_tests_properties(scripts.setup PROPERTIES TIMEOUT 60)
# no name defined twice in one target's anonymous namespaces (the sanitizers' unity batches)
add_test(NAME scripts.unity_names
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/unity_names_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.unity_names PROPERTIES TIMEOUT 60)

# the Python module's tests (pytest), where the module is built
if(TARGET disnode_python)
  add_subdirectory(python)
endif()

# end-to-end tests of the disnode program (scripts run by ctest)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# an installed disnode used by a project of its own through find_package and pkg-config
# (tests/consumer/); not under the sanitizers, whose libraries a plain consumer does not link
if(NOT DISNODE_SANITIZE)
  add_test(NAME package.consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
           -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DCXX=${CMAKE_CXX_COMPILER}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(package.consumer PROPERTIES TIMEOUT 900)
endif()

# the Debian package: made by cpack, unpacked with dpkg -x, its program run from there
add_test(NAME package.deb COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/consumer/deb_test.py
         --build ${CMAKE_BINARY_DIR} --disnode $<TARGET_FILE:disnode>)
# label `package`: what it checks is the packaging, not code a sanitizer would see
set_tests_properties(package.deb PROPERTIES TIMEOUT 600 LABELS package)
