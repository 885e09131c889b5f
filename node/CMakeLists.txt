# The node and the commands that `disnode` runs, one folder (and one library) per job:
#   io/     files and processes: CSV and JSON text, child processes, the input error
#   net/    the wire: multicast sockets, addresses, the tools' event loop, pcap files
#   live/   the networked node: its frame loop, local flight, logs, world view and pictures
#   web/    the web seat: HTTP, WebSocket and the page
#   sweep/  network-load experiments: the grid, the simulated network, the report
#   tools/  the offline tools: fly, workbench, plot, inspect, record, replay, report
#   cli/    the command line (the disnode program) and `disnode run`'s wiring
#   dis/    the DIS glue: send policy and dead-reckoned entity table (no sockets, no logging)
#   battle/ weapons, collisions and damage by the DIS rule (pure logic over dis's tables)
# Each library links only what it uses; io and net know no other room, live builds on them, and
# web, sweep and tools on live. Only cli knows all.

# disnode_room(ROOM LINKS...): node/ROOM/*.cpp as the static library disnode_ROOM
# (disnode::ROOM), its headers included as "node/ROOM/FILE.hpp"
function(disnode_room room)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/main\\.cpp$")  # a program's, not the library's
  add_library(disnode_${room} STATIC ${sources})
  add_library(disnode::${room} ALIAS disnode_${room})
  target_include_directories(disnode_${room} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(disnode_${room} ${ARGN})
endfunction()

# The files the program carries as text, so that it runs from anywhere: the Python scripts it
# runs (the plots of `disnode plot`, the report of `disnode sweep`) and the web seat's page.
# embed_text(TARGET FILE SYMBOL): node/ROOM/FILE becomes the string_view SYMBOL in the generated
# header "node/ROOM/FILE.hpp"
function(embed_text target text_file text_symbol)
  file(RELATIVE_PATH room_dir ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${text_file} text)
  configure_file(${PROJECT_SOURCE_DIR}/node/embedded_text.hpp.in
                 ${CMAKE_CURRENT_BINARY_DIR}/generated/${room_dir}/${text_file}.hpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${text_file})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endfunction()

add_subdirectory(dis)
add_subdirectory(io)
add_subdirectory(net)
add_subdirectory(battle)
add_subdirectory(live)
add_subdirectory(web)
add_subdirectory(tools)
add_subdirectory(sweep)
add_subdirectory(cli)

# The installed node library, for a program that embeds a node: disnode::node brings the live
# node and the rooms it builds on (their headers under include/disnode/node/)
add_library(disnode_node INTERFACE)
add_library(disnode::node ALIAS disnode_node)
target_link_libraries(disnode_node INTERFACE disnode_live)
set_target_properties(disnode_node PROPERTIES EXPORT_NAME node)
target_include_directories(disnode_node INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/disnode>)
foreach(room io net battle live)
  set_target_properties(disnode_${room} PROPERTIES EXPORT_NAME node_${room})
  install(DIRECTORY ${room}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/disnode/node/${room}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS disnode_node disnode_io disnode_net disnode_battle disnode_live EXPORT disnode-node-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT disnode-node-targets NAMESPACE disnode:: DESTINATION ${DISNODE_CMAKE_DIR})
