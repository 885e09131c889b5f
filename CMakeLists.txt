cmake_minimum_required(VERSION 3.25)
project(disnode VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# every executable (disnode, tests, benchmarks) lands in build/bin
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# OFF; ON (or address): AddressSanitizer and UndefinedBehaviorSanitizer; thread: ThreadSanitizer
set(DISNODE_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address and undefined), thread")
option(DISNODE_TESTS "Build the tests" ON)
option(DISNODE_BENCHMARKS "Build the benchmarks (with the tests)" ON)
option(DISNODE_PORTABLE_KERNEL "The flight model's kernel without x86 intrinsics, as on other CPUs" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion)
# no fused multiply-add formed by the compiler anywhere: the same bits on every CPU, whether it
# has FMA (x86-64-v3 and up, aarch64) or not (the x86-64 baseline)
add_compile_options(-ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # g++ 12 reports -Wrestrict false positives inside libstdc++'s std::string at -O3 (GCC bug 105329)
  add_compile_options(-Wno-restrict)
endif()
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # a unity build #includes each .cpp into a batch file, so g++ warns of a class whose members'
  # types come from that .cpp's anonymous namespace (Renderer::Gpu, RunLogs::Batch,
  # Transport::Addresses) as it would of one in a header; each .cpp is still in one translation
  # unit only
  add_compile_options(-Wno-subobject-linkage)
endif()
if(DISNODE_SANITIZE STREQUAL "thread")
  # -Wno-tsan: Asio's atomic_thread_fence, which TSan does not model, is not ours to change
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
elseif(DISNODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ON: only the libraries that need no more than Eigen and toml++ (pdu, dynamics, config) and
# their tests, as scripts/test-arm cross-builds them; no program, renderer or benchmarks
option(DISNODE_CORE_ONLY "Only the pdu, dynamics and config libraries and their tests" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
add_subdirectory(pdu)
add_subdirectory(dynamics)
add_subdirectory(config)

if(NOT DISNODE_CORE_ONLY)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS system)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
  pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
  find_package(PNG REQUIRED)
  find_package(Freetype REQUIRED)
  add_subdirectory(render)
  add_subdirectory(node)
endif()

if(DISNODE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
