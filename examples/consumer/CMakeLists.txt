# A project of its own that uses an installed binpick:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/binpick
#   cmake --build build-consumer && build-consumer/plan_grasps
cmake_minimum_required(VERSION 3.22)
project(binpick_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(binpick 0.1 REQUIRED)
add_executable(plan_grasps plan_grasps.cc)
target_link_libraries(plan_grasps PRIVATE binpick::core)
