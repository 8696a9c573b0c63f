# The `binpick` Python package: _binpick (pybind11, the C++ libraries underneath) and the
# pure-Python modules beside it. Importable from the build tree with
# PYTHONPATH=<build>/python; `cmake --install` puts it in
# <prefix>/lib/python3/dist-packages/binpick (Debian's layout for /usr/bin/python3).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)
find_package(pybind11 CONFIG REQUIRED)

# A shared module links the static layers: they must be position-independent.
set_target_properties(binpick_core binpick_io binpick_sim binpick_eval
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(_binpick MODULE NO_EXTRAS ${python_sources})
target_link_libraries(_binpick PRIVATE binpick_eval)
binpick_set_warnings(_binpick)
set(binpick_python_dir ${CMAKE_CURRENT_BINARY_DIR}/binpick)
set_target_properties(_binpick PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${binpick_python_dir})

file(GLOB python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/binpick/*.py)
set(copied)
foreach(f ${python_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${binpick_python_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${binpick_python_dir}/${name}
                     DEPENDS ${f})
  list(APPEND copied ${binpick_python_dir}/${name})
endforeach()
add_custom_target(binpick_python_files ALL DEPENDS ${copied})
add_dependencies(_binpick binpick_python_files)

set(BINPICK_PYTHON_INSTALL_DIR lib/python3/dist-packages/binpick
    CACHE STRING "Where `cmake --install` puts the binpick package (relative to the prefix)")
install(TARGETS _binpick LIBRARY DESTINATION ${BINPICK_PYTHON_INSTALL_DIR})
install(FILES ${python_files} DESTINATION ${BINPICK_PYTHON_INSTALL_DIR})
