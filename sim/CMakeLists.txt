# binpick_sim: everything that touches MuJoCo, OSMesa and assimp; scenario files.
# Debian's mujocoConfig.cmake names /usr/include/libqhull_r/, which no package needed here
# installs, so the library is found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_package(assimp REQUIRED)
find_package(Boost REQUIRED)  # header-only Boost.Geometry for top-view outlines
find_package(PNG REQUIRED)  # 16-bit depth images (sim/sensor/capture_io.cc)
file(GLOB_RECURSE sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(binpick_sim STATIC ${sim_sources})
add_library(binpick::sim ALIAS binpick_sim)
target_include_directories(binpick_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/binpick>)
target_include_directories(binpick_sim SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(binpick_sim PUBLIC binpick_io nlohmann_json::nlohmann_json ${MUJOCO_LIBRARY}
                      PRIVATE assimp::assimp Boost::headers PNG::PNG)
# Last-resort location of models/ and scenarios/ (see FindDataDir in sim/scene/workpiece.h).
target_compile_definitions(binpick_sim PRIVATE BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
binpick_set_warnings(binpick_sim)
# Off-screen rendering (sim/render/): OSMesa, found like MuJoCo.
# libEGL must not be linked into the same program: MuJoCo's GL loader would pick it.
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
target_link_libraries(binpick_sim PRIVATE ${OSMESA_LIBRARY})
