# The command line: the disnode program's subcommands and their options, and `disnode run`'s
# wiring of the node, the web seat and the renderer
disnode_room(cli PUBLIC disnode::web disnode::sweep CLI11::CLI11 PRIVATE spdlog::spdlog)
add_executable(disnode main.cpp)
# what `disnode --version` prints
target_compile_definitions(disnode PRIVATE DISNODE_VERSION="${PROJECT_VERSION}")
target_link_libraries(disnode PRIVATE disnode::cli spdlog::spdlog)
install(TARGETS disnode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
