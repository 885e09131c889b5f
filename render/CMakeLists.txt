# Offscreen rendering of a world snapshot. Knows dynamics types only.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(disnode_render STATIC ${sources})
add_library(disnode::render ALIAS disnode_render)
target_include_directories(disnode_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(disnode_render PUBLIC disnode::dynamics
                      PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype)
# GL itself stays inside the library
disnode_install(render INTERNAL gl.hpp shaders.hpp)
