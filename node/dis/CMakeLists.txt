# From an entity's state to Entity State PDUs by the send policy, and from received PDUs to
# dead-reckoned entities. The pdu and dynamics libraries only: no sockets, no logging.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(disnode_dis STATIC ${sources})
add_library(disnode::dis ALIAS disnode_dis)
# included as "dis/announcer.hpp", as every library's headers are "<lib>/<file>.hpp"
target_include_directories(disnode_dis PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/node>)
target_link_libraries(disnode_dis PUBLIC disnode::pdu disnode::dynamics)
disnode_install(dis)
