# Flight model, orientation, engine, atmosphere, trim, geodesy, dead reckoning. Eigen only.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(disnode_dynamics STATIC ${sources})
add_library(disnode::dynamics ALIAS disnode_dynamics)
target_include_directories(disnode_dynamics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(disnode_dynamics PUBLIC Eigen3::Eigen)
# dynamics/lanes.hpp passes GCC vectors of doubles only to always-inlined functions, so the
# note that their calling convention differs with and without AVX does not apply (the build
# tree only: there the tests include it; no installed header does)
target_compile_options(disnode_dynamics PUBLIC $<BUILD_INTERFACE:-Wno-psabi>)
# the flight model is built without floating-point contraction (no fused multiply-add: the top
# level's -ffp-contract=off), so that its x86-64-v4, x86-64-v3 and baseline clones (model.cpp,
# model_lanes.cpp), its portable build and an aircraft flown in a lane of advance_frame() get the
# bits of heun_step(); and without errno from sqrt, so that a sqrt of Lanes is one instruction
set_source_files_properties(model_lanes.cpp trim.cpp fleet.cpp scripted_flight.cpp
  orientation.cpp atmosphere.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# the one-aircraft step also without the auto-vectoriser's packing into short vectors, which
# measured slower (110 against 93 ns a step); advance_frame's vectors are written out, not found
set_source_files_properties(model.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-tree-slp-vectorize")
# Eigen's vector code for ARM (NEON) multiplies and adds in one fused instruction (vfmaq_f64
# where __ARM_FEATURE_FMA is defined), which -ffp-contract=off does not reach: a product such as
# Fleet::snapshot's C (v-dot + omega x v) then differs from x86-64's in the last bit
# (tests/dynamics/flight_hashes.txt). Without the macro Eigen's NEON code multiplies, then adds
# (vmlaq_f64), in the order of its SSE2 code; its scalar code (EIGEN_DONT_VECTORIZE) would sum
# in another order.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  target_compile_options(disnode_dynamics PUBLIC -U__ARM_FEATURE_FMA)
endif()
# the kernel without x86 intrinsics and clones, as on other CPUs (dynamics/lanes.hpp, which is
# internal: the installed headers do not depend on it)
if(DISNODE_PORTABLE_KERNEL)
  target_compile_definitions(disnode_dynamics PUBLIC $<BUILD_INTERFACE:DISNODE_PORTABLE_KERNEL>)
endif()
# ThreadSanitizer instruments the target_clones resolvers of model.cpp and model_lanes.cpp, which
# the loader runs before TSan is set up (a crash at start); the model has no threads of its own,
# so those two files are built without it
if(DISNODE_SANITIZE STREQUAL "thread")
  set_property(SOURCE model.cpp model_lanes.cpp APPEND PROPERTY COMPILE_OPTIONS
               -fno-sanitize=thread)
endif()
# the vector kernel and what carries its types stay out of the installed headers
disnode_install(dynamics INTERNAL lanes.hpp engine.hpp model_kernel.hpp model_lanes.hpp format.hpp)
