# Networking, entity table, frame loop and the command line. The only folder that knows all.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

add_library(disnode_node STATIC ${sources})
add_library(disnode::node ALIAS disnode_node)
target_include_directories(disnode_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(disnode_node PUBLIC disnode::pdu disnode::dynamics disnode::config
                      disnode::render Boost::system spdlog::spdlog PkgConfig::PCAP CLI11::CLI11
                      nlohmann_json::nlohmann_json)

# The Python scripts the program runs (the plots of `disnode plot`, the report of `disnode
# sweep`), built into it as text so that it runs from anywhere: node/NAME.py becomes the
# string_view SYMBOL in the generated header node/NAME_script.hpp
function(embed_python_script script_file script_symbol)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${script_file} script_text)
  get_filename_component(stem ${script_file} NAME_WE)
  configure_file(embedded_script.hpp.in
                 ${CMAKE_CURRENT_BINARY_DIR}/generated/node/${stem}_script.hpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script_file})
endfunction()
embed_python_script(plot_run.py kPlotScript)
embed_python_script(sweep_report.py kSweepReportScript)
target_include_directories(disnode_node PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(disnode main.cpp)
target_link_libraries(disnode PRIVATE disnode::node)
