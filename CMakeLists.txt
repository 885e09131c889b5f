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
  # UBSan without its null, object-size, alignment and pointer-overflow checks, which cost a
  # quarter of the build (docs/performance.md) and of which ASan catches the null and
  # out-of-bounds accesses itself; the fuzzers (scripts/fuzz) keep all of them over the decoders
  # and parsers, where untrusted bytes are read
  add_compile_options(-fsanitize=address,undefined
    -fno-sanitize=null,object-size,alignment,pointer-overflow -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ON: only the libraries that need no more than Eigen and toml++ (pdu, dynamics, config) and
# their tests, as scripts/test-arm cross-builds them; no program, renderer or benchmarks
option(DISNODE_CORE_ONLY "Only the pdu, dynamics and config libraries and their tests" OFF)

# Installation (`cmake --install build --prefix P`): each library as disnode::<name> in the CMake
# package disnode (P/lib/cmake/disnode, a component per library) and as disnode-<name>.pc, its
# public headers under P/include/disnode/<name>/. The source tree includes every header as
# "<name>/<file>.hpp" and the installed tree mirrors it: an installed header's own includes
# resolve with P/include/disnode on the path, and users write <disnode/pdu/...> against P/include.
include(GNUInstallDirs)
set(DISNODE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/disnode)

# Installs library disnode_<name> (export set disnode-<name>-targets) and the headers of the
# calling folder, all but the INTERNAL ones, which no installed header includes.
function(disnode_install name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "INTERNAL")
  set_target_properties(disnode_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(disnode_${name} INTERFACE
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/disnode>)
  install(TARGETS disnode_${name} EXPORT disnode-${name}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT disnode-${name}-targets NAMESPACE disnode:: DESTINATION ${DISNODE_CMAKE_DIR})
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  if(arg_INTERNAL)
    list(REMOVE_ITEM headers ${arg_INTERNAL})
  endif()
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/disnode/${name})
endfunction()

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
  add_subdirectory(python)
endif()

if(DISNODE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# what the build installed beside the libraries: the shipped aircraft, exercises and scenarios
# (exercises name their aircraft files relative to themselves, as in the source tree)
install(DIRECTORY config/aircraft config/exercises config/scenarios
        DESTINATION ${CMAKE_INSTALL_DATADIR}/disnode)

# the CMake package: find_package(disnode CONFIG [COMPONENTS ...]) loads the components asked
# for (all installed without COMPONENTS), what they build on, and the packages they link
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_BINARY_DIR}/package/disnodeConfig.cmake.in [=[
@PACKAGE_INIT@
# disnode's libraries as imported targets disnode::<name>, one component each, e.g.
#   find_package(disnode 0.1 CONFIG REQUIRED COMPONENTS dis)   # the DIS glue, pdu and dynamics
# The libraries are static: a component looks for the packages its implementation links too.
include(CMakeFindDependencyMacro)

# every library in the order they build on each other, and what each builds on
set(_disnode_libraries pdu dynamics config dis render node)
set(_disnode_uses_config pdu dynamics)
set(_disnode_uses_dis pdu dynamics)
set(_disnode_uses_render dynamics)
set(_disnode_uses_node pdu dynamics config dis render)

# a pkg-config module as PkgConfig::<prefix>, or disnode not found
macro(_disnode_pkg_config prefix module)
  find_dependency(PkgConfig)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    set(disnode_FOUND FALSE)
    set(disnode_NOT_FOUND_MESSAGE "disnode needs the pkg-config module ${module}")
    return()
  endif()
endmacro()

set(_disnode_wanted ${disnode_FIND_COMPONENTS})
if(NOT _disnode_wanted)
  foreach(_disnode_c IN LISTS _disnode_libraries)
    if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/disnode-${_disnode_c}-targets.cmake)
      list(APPEND _disnode_wanted ${_disnode_c})
    endif()
  endforeach()
endif()
set(_disnode_load)
foreach(_disnode_c IN LISTS _disnode_wanted)
  list(APPEND _disnode_load ${_disnode_c} ${_disnode_uses_${_disnode_c}})
endforeach()

foreach(_disnode_c IN LISTS _disnode_libraries)
  if(NOT _disnode_c IN_LIST _disnode_load OR TARGET disnode::${_disnode_c}
     OR NOT EXISTS ${CMAKE_CURRENT_LIST_DIR}/disnode-${_disnode_c}-targets.cmake)
    continue()
  endif()
  if(_disnode_c STREQUAL "dynamics")
    find_dependency(Eigen3 3.4 NO_MODULE)
  elseif(_disnode_c STREQUAL "config")
    find_dependency(tomlplusplus)
  elseif(_disnode_c STREQUAL "render")
    find_dependency(PNG)
    find_dependency(Freetype)
    _disnode_pkg_config(OSMESA osmesa)
  elseif(_disnode_c STREQUAL "node")
    find_dependency(Boost 1.74 COMPONENTS system)
    find_dependency(nlohmann_json 3)
    find_dependency(spdlog)
    _disnode_pkg_config(PCAP libpcap)
  endif()
  include(${CMAKE_CURRENT_LIST_DIR}/disnode-${_disnode_c}-targets.cmake)
  set(disnode_${_disnode_c}_FOUND TRUE)
endforeach()
check_required_components(disnode)
]=])
configure_package_config_file(${CMAKE_BINARY_DIR}/package/disnodeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/package/disnodeConfig.cmake INSTALL_DESTINATION ${DISNODE_CMAKE_DIR})
# 0.x: a minor version may change the interface
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/disnodeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/disnodeConfig.cmake
              ${CMAKE_BINARY_DIR}/package/disnodeConfigVersion.cmake
        DESTINATION ${DISNODE_CMAKE_DIR})

# disnode-<name>.pc for every library installed, relocatable (paths from its own folder); the
# libraries are static, so Requires names what their implementation links too
function(disnode_pkg_config name description requires)
  if(NOT TARGET disnode_${name})
    return()
  endif()
  set(libs -ldisnode_${name})
  if(name STREQUAL "node")  # the node's rooms that are installed (node/CMakeLists.txt)
    set(libs -ldisnode_live -ldisnode_net -ldisnode_io)
  endif()
  file(RELATIVE_PATH to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" to_prefix ${to_prefix})
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/package/disnode-${name}.pc @ONLY CONTENT
"prefix=\${pcfiledir}/${to_prefix}
includedir=\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}
libdir=\${prefix}/${CMAKE_INSTALL_LIBDIR}

Name: disnode-${name}
Description: ${description}
Version: ${PROJECT_VERSION}
Requires: ${requires}
Cflags: -I\${includedir} -I\${includedir}/disnode
Libs: -L\${libdir} ${libs} ${ARGN}
")
  install(FILES ${CMAKE_BINARY_DIR}/package/disnode-${name}.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
disnode_pkg_config(pdu "disnode: DIS Entity State PDUs, encode and decode" "")
disnode_pkg_config(dynamics "disnode: flight model, geodesy, dead reckoning, send policy" "eigen3")
disnode_pkg_config(config "disnode: aircraft data and exercise files"
                   "disnode-pdu disnode-dynamics tomlplusplus")
disnode_pkg_config(dis "disnode: from entity state to ESPDUs and back to dead-reckoned entities"
                   "disnode-pdu disnode-dynamics")
disnode_pkg_config(render "disnode: offscreen rendering of a world snapshot"
                   "disnode-dynamics osmesa libpng freetype2")
disnode_pkg_config(node "disnode: the networked node (sockets, pcap, frame loop, logs, world view)"
                   "disnode-dis disnode-config disnode-render libpcap libturbojpeg spdlog nlohmann_json"
                   -lboost_system)

# `cpack -G DEB` in the build folder: disnode_<version>_<arch>.deb of everything installed, its
# Depends: from the shared libraries the program links (dpkg-shlibdeps)
set(CPACK_PACKAGE_NAME disnode)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Networked flight-simulation node speaking DIS (IEEE 1278.1)")
set(CPACK_PACKAGE_CONTACT "disnode developers <disnode@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# what building against the libraries needs (their headers and static links), and what two of
# the program's commands run: plot (matplotlib) and run --render's video (ffmpeg)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev (>= 3.4), libtomlplusplus-dev, \
libboost-system-dev, nlohmann-json3-dev, libspdlog-dev, libpcap-dev, libturbojpeg0-dev, \
libosmesa6-dev, libpng-dev, libfreetype-dev, python3-matplotlib, ffmpeg")
# besides the shared libraries: the fonts the renderer draws its text with (render/font.hpp), and
# what the Python module needs, when it is built (python/CMakeLists.txt)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
if(DISNODE_PYTHON_DEPENDS)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${DISNODE_PYTHON_DEPENDS}")
endif()
set(CPACK_GENERATOR DEB)
include(CPack)
