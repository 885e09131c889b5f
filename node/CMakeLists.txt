# Networking, entity table, frame loop and the command line. The only folder that knows all.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(disnode_node STATIC ${sources})
add_library(disnode::node ALIAS disnode_node)
target_include_directories(disnode_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(disnode_node PUBLIC disnode::pdu disnode::dynamics disnode::config
                      disnode::render Boost::system spdlog::spdlog PkgConfig::PCAP CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(disnode main.cpp)
target_link_libraries(disnode PRIVATE disnode::node)
