# flight_csv: the stored-hash flights (tests/dynamics/flight_hashes.txt) on each kernel variant
# this build can choose. On x86-64 the library's kernel picks a target_clones clone at load time,
# the one this CPU has; to fly every clone, flight_csv_<arch> links its own copy of model.cpp and
# model_lanes.cpp built with DISNODE_KERNEL_ARCH=<arch> (that clone's code alone: the same source
# and target attribute) and flight_csv_portable one built with DISNODE_PORTABLE_KERNEL. Objects
# on the link line come before the library's archive, so its model.o and model_lanes.o are not
# linked.
set(dynamics_dir ${PROJECT_SOURCE_DIR}/dynamics)
set(kernel_sources ${dynamics_dir}/model.cpp ${dynamics_dir}/model_lanes.cpp)
foreach(source IN LISTS kernel_sources)  # the library's per-file options (dynamics/CMakeLists.txt)
  get_source_file_property(options ${source} DIRECTORY ${dynamics_dir} COMPILE_OPTIONS)
  set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS "${options}")
endforeach()

function(flight_hash_test name program)
  add_test(NAME dynamics.flight_hashes.${name}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/../flight_hashes.py --program ${program} ${ARGN})
  set_tests_properties(dynamics.flight_hashes.${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endfunction()

add_executable(flight_csv flight_csv.cpp)
target_link_libraries(flight_csv PRIVATE disnode::config)
if(CMAKE_CROSSCOMPILING)
  string(JOIN " " runner ${CMAKE_CROSSCOMPILING_EMULATOR})
  flight_hash_test(${CMAKE_SYSTEM_PROCESSOR} $<TARGET_FILE:flight_csv> "--runner=${runner}")
  return()
endif()
if(TARGET disnode)  # and `disnode fly`'s CSV
  flight_hash_test(loaded $<TARGET_FILE:flight_csv> --disnode $<TARGET_FILE:disnode>)
else()
  flight_hash_test(loaded $<TARGET_FILE:flight_csv>)
endif()

if(CMAKE_SYSTEM_PROCESSOR STREQUAL "x86_64" AND NOT DISNODE_PORTABLE_KERNEL)
  foreach(variant x86-64 x86-64-v3 x86-64-v4 portable)
    add_library(flight_kernel_${variant} OBJECT ${kernel_sources})
    target_link_libraries(flight_kernel_${variant} PRIVATE disnode::dynamics)
    if(variant STREQUAL "portable")
      target_compile_definitions(flight_kernel_${variant} PRIVATE DISNODE_PORTABLE_KERNEL)
    else()
      target_compile_definitions(flight_kernel_${variant} PRIVATE DISNODE_KERNEL_ARCH="${variant}")
    endif()
    add_executable(flight_csv_${variant} flight_csv.cpp $<TARGET_OBJECTS:flight_kernel_${variant}>)
    target_link_libraries(flight_csv_${variant} PRIVATE disnode::config)
  endforeach()
  flight_hash_test(x86-64 $<TARGET_FILE:flight_csv_x86-64>)
  flight_hash_test(x86-64-v3 $<TARGET_FILE:flight_csv_x86-64-v3> --require avx2 --require fma)
  flight_hash_test(x86-64-v4 $<TARGET_FILE:flight_csv_x86-64-v4> --require avx512f)
  flight_hash_test(portable $<TARGET_FILE:flight_csv_portable>)
endif()
