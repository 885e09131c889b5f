# ctest's consumer test: installs the build into a temporary prefix, builds tests/consumer/ against
# it with find_package(disnode CONFIG) and runs it, builds the same program with pkg-config's
# flags, then removes the prefix. cmake -DBUILD_DIR=... -DLIBDIR=... -DCXX=... -P run.cmake
string(RANDOM LENGTH 8 suffix)
set(scratch ${BUILD_DIR}/consumer-${suffix})
set(prefix ${scratch}/prefix)

# runs a command; on failure removes the scratch folder and fails with its output
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    file(REMOVE_RECURSE ${scratch})
    message(FATAL_ERROR "consumer: ${what} failed (${status}):\n${out}")
  endif()
  message(STATUS "consumer: ${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
step("configure with find_package" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}
     -B ${scratch}/build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX}
     -DCMAKE_PREFIX_PATH=${prefix})
step("build (and every installed header alone)" ${CMAKE_COMMAND} --build ${scratch}/build
     --parallel 2)
step("run" ${scratch}/build/consumer ${prefix}/share/disnode)
message(STATUS "${step_output}")

# the same program from pkg-config's flags alone
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
step("pkg-config" pkg-config --cflags --libs disnode-dis disnode-config)
string(STRIP "${step_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
step("build with pkg-config" ${CXX} -std=c++20 ${CMAKE_CURRENT_LIST_DIR}/consumer.cpp ${flags}
     -o ${scratch}/consumer-pc)
step("run the pkg-config build" ${scratch}/consumer-pc ${prefix}/share/disnode)

file(REMOVE_RECURSE ${scratch})
