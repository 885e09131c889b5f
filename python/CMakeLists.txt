# The Python module `disnode` (pybind11, built for Debian's /usr/bin/python3). The build tree's
# python/disnode/ holds the extension and the package's __init__.py, so that
# PYTHONPATH=build/python imports it; `cmake --install` puts both into
# lib/python3/dist-packages/disnode (component python).
# Not under the sanitizers: a module built with them cannot be loaded by an interpreter built
# without them.
if(DISNODE_SANITIZE)
  return()
endif()

set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(pybind11 2.10 CONFIG REQUIRED)

# A static library linked into a shared module must be position-independent: the libraries the
# module links, by name, and every library of this project they link in turn.
function(disnode_position_independent target)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  get_target_property(imported ${target} IMPORTED)
  if(imported)
    return()
  endif()
  set_property(TARGET ${target} PROPERTY POSITION_INDEPENDENT_CODE ON)
  get_target_property(linked ${target} LINK_LIBRARIES)
  foreach(library IN LISTS linked)
    if(TARGET ${library})
      disnode_position_independent(${library})
    endif()
  endforeach()
endfunction()

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/disnode)
# NO_EXTRAS: without pybind11's link-time optimisation and stripping, built as the libraries are
pybind11_add_module(disnode_python MODULE NO_EXTRAS module.cpp flight.cpp pdu.cpp)
target_link_libraries(disnode_python PRIVATE disnode::tools)
disnode_position_independent(disnode::tools)
# only the shared libraries it calls (not the renderer's OSMesa): a shorter import
target_link_options(disnode_python PRIVATE -Wl,--as-needed)
set_target_properties(disnode_python PROPERTIES OUTPUT_NAME _disnode
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(disnode/__init__.py ${package_dir}/__init__.py COPYONLY)

# the Debian package's Depends: for the module (dpkg-shlibdeps sees no Python in it): the Python
# it was built for, whose ABI its file name carries, and NumPy, whose arrays fly() returns
math(EXPR next_minor "${Python_VERSION_MINOR} + 1")
set(DISNODE_PYTHON_DEPENDS "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), \
python3 (<< ${Python_VERSION_MAJOR}.${next_minor}), python3-numpy" PARENT_SCOPE)

install(TARGETS disnode_python LIBRARY DESTINATION lib/python3/dist-packages/disnode
        COMPONENT python)
install(FILES disnode/__init__.py DESTINATION lib/python3/dist-packages/disnode COMPONENT python)
