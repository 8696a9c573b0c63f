cmake_minimum_required(VERSION 3.22)
project(binpick VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BINPICK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BINPICK_BUILD_TESTS "Build the test suite" ON)
option(BINPICK_BUILD_BENCH "Build the benchmarks (when Google Benchmark is found)" ON)
option(BINPICK_FUZZ "Build the libFuzzer targets (clang only)" OFF)
# The Python module (python/, docs/python.md): on when Debian's pybind11 is found.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built and tested for")
find_package(Python3 COMPONENTS Interpreter Development NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
# Off by default in sanitizer and fuzz builds: the interpreter would need the sanitizer
# runtime preloaded to load the module.
set(binpick_python_default OFF)
if(pybind11_FOUND AND NOT BINPICK_SANITIZE AND NOT BINPICK_FUZZ)
  set(binpick_python_default ON)
endif()
option(BINPICK_PYTHON "Build the Python module (pybind11)" ${binpick_python_default})

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BinpickWarnings)
include(BinpickTesting)

if(BINPICK_SANITIZE OR BINPICK_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The layers, each a library that may include only the ones before it:
# core (Eigen) -> io (JSON) -> sim (MuJoCo, OSMesa, assimp) -> eval (trials, reports, CLI).
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(eval)
if(BINPICK_PYTHON)
  add_subdirectory(python)
endif()

if(BINPICK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
# Shapes shared by the tests and the benchmarks.
if(BINPICK_BUILD_TESTS OR BINPICK_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(BINPICK_BUILD_TESTS)
  add_subdirectory(tests)
  if(BINPICK_PYTHON)
    add_subdirectory(tests/python)
  endif()
endif()
if(BINPICK_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks not built")
  endif()
endif()
if(BINPICK_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation: the executable, the four libraries with their headers (under
# include/binpick/, so that `#include "core/planner/grasp.h"` works as in the tree), the
# package configuration for find_package(binpick), and the data under share/binpick/.
include(CMakePackageConfigHelpers)
set(BINPICK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/binpick)
set(BINPICK_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/binpick)
foreach(layer core io sim eval)
  set_target_properties(binpick_${layer} PROPERTIES EXPORT_NAME ${layer})  # binpick::${layer}
endforeach()
install(TARGETS binpick_core binpick_io binpick_sim binpick_eval EXPORT binpickTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS binpick RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer core io sim eval)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/binpick/${layer}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY models scenarios DESTINATION ${BINPICK_INSTALL_DATADIR})
install(EXPORT binpickTargets NAMESPACE binpick:: DESTINATION ${BINPICK_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/binpickConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/binpickConfig.cmake
  INSTALL_DESTINATION ${BINPICK_INSTALL_CMAKEDIR} PATH_VARS BINPICK_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/binpickConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/binpickConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/binpickConfigVersion.cmake
        DESTINATION ${BINPICK_INSTALL_CMAKEDIR})
