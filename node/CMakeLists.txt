# Networking, entity table, frame loop and the command line. The only folder that knows all.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

# `disnode sweep`'s report script, embedded so the program runs from any directory
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sweep_report.py SWEEP_REPORT_PY)
configure_file(sweep_report_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/sweep_report_script.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS sweep_report.py)
list(APPEND sources ${CMAKE_CURRENT_BINARY_DIR}/sweep_report_script.cpp)

add_library(disnode_node STATIC ${sources})
add_library(disnode::node ALIAS disnode_node)
target_include_directories(disnode_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(disnode_node PUBLIC disnode::pdu disnode::dynamics disnode::config
                      disnode::render Boost::system spdlog::spdlog PkgConfig::PCAP CLI11::CLI11
                      PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)

add_executable(disnode main.cpp)
target_link_libraries(disnode PRIVATE disnode::node)
