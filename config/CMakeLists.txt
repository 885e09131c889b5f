# The aircraft data file and the exercise file: parsers. Shipped files live beside them.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(disnode_config STATIC ${sources})
add_library(disnode::config ALIAS disnode_config)
target_include_directories(disnode_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(disnode_config PUBLIC disnode::dynamics disnode::pdu PRIVATE tomlplusplus::tomlplusplus)
disnode_install(config)
