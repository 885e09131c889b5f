# The node: networking, the frame loop, the web seat and the offline tools (fly, sweep, plot...)
# that `disnode` runs; dis/ is its DIS glue, cli/ its command line. The only folder that knows all.
add_subdirectory(dis)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

add_library(disnode_node STATIC ${sources})
add_library(disnode::node ALIAS disnode_node)
target_include_directories(disnode_node PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(disnode_node PUBLIC disnode::dis disnode::config disnode::render Boost::system
                      nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog PkgConfig::PCAP PkgConfig::TURBOJPEG)

# The files the program carries as text, so that it runs from anywhere: the Python scripts it
# runs (the plots of `disnode plot`, the report of `disnode sweep`) and the web seat's page.
# node/PATH becomes the string_view SYMBOL in the generated header node/PATH.hpp
function(embed_text text_file text_symbol)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${text_file} text)
  configure_file(embedded_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/node/${text_file}.hpp
                 @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${text_file})
endfunction()
embed_text(plot_run.py kPlotScript)
embed_text(sweep_report.py kSweepReportScript)
embed_text(web_page/index.html kWebIndexHtml)
embed_text(web_page/seat.js kWebSeatJs)
embed_text(web_page/map.js kWebMapJs)
embed_text(web_page/pilot.js kWebPilotJs)
embed_text(web_page/style.css kWebStyleCss)
target_include_directories(disnode_node PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Boost.Beast (node/web_server.cpp) with the standard string_view
target_compile_definitions(disnode_node PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
disnode_install(node)

add_subdirectory(cli)
