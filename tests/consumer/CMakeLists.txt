# A project of someone else's that uses an installed disnode: run by tests/consumer/run.cmake
# (ctest's consumer.cmake), configured with CMAKE_PREFIX_PATH at the prefix it installed.
cmake_minimum_required(VERSION 3.25)
project(disnode_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wpedantic -Werror)

# only the components it uses: no Boost, OSMesa or libpcap needed for these
find_package(disnode 0.1 CONFIG REQUIRED COMPONENTS dis config)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE disnode::dis disnode::config)

# every installed header compiles alone, as <disnode/LIB/FILE.hpp>: none needs a header that
# was not installed
find_package(disnode 0.1 CONFIG REQUIRED)
get_target_property(include_dirs disnode::pdu INTERFACE_INCLUDE_DIRECTORIES)
list(GET include_dirs 0 include_dir)  # PREFIX/include
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/disnode/*.hpp)
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER ${header} name)
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/headers/${name}.cpp CONTENT "#include <${header}>\n")
  list(APPEND header_sources ${CMAKE_BINARY_DIR}/headers/${name}.cpp)
endforeach()
add_library(headers_alone OBJECT ${header_sources})
target_link_libraries(headers_alone PRIVATE disnode::node)
# each is only compiled to be checked: without optimisation (-O0 after the build type's -O3)
target_compile_options(headers_alone PRIVATE -O0)
