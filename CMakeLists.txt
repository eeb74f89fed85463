# Quadruped whole-body locomotion firmware (Raiola et al. 2020), top level.
#
# Rooms (see ../shared/DESIGN.md and README.md):
#   codegen/   host tool wbc-codegen: URDF -> fixed-size model code (urdfdom, Eigen)
#   robots/    URDFs + parameter files; generates one model library per robot
#   firmware/  controller libraries (Eigen + std only) and the deployment binary
#   hal/       hardware boundary: sensor/command structs, Hal interface, CAN
#   sim_host/  MuJoCo world, sim Hal backend, wbc-sim
#   toolchain/ cross toolchains and scripts
#   tests/     unit, oracle, closed-loop, benchmark targets
cmake_minimum_required(VERSION 3.22)
project(wbc_quadruped VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WbcOptions)
include(WbcCodegen)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Host tools (code generator, simulator) need urdfdom/MuJoCo; a cross build of
# the firmware sets WBC_HOST_TOOLS=OFF and points WBC_CODEGEN_EXECUTABLE at a
# host-built wbc-codegen (see toolchain/README.md).
if(WBC_HOST_TOOLS)
  add_subdirectory(codegen)
endif()
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(robots)
if(WBC_HOST_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/CMakeLists.txt)
  add_subdirectory(sim_host)
endif()

if(WBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
