# sim_host/: host-only MuJoCo simulator (wbc_sim library + wbc-sim runner).
# Needs libmujoco-dev (MuJoCo 2.2.2): headers in /usr/include/mujoco, lib libmujoco.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)

add_library(wbc_sim STATIC
  terrain.cpp world.cpp sim_hal.cpp scenario.cpp runner.cpp
  controllers.cpp stand_sim_controller.cpp wbc_sim_controller.cpp robot_params.cpp)
target_include_directories(wbc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${MUJOCO_INCLUDE_DIR})
target_link_libraries(wbc_sim PUBLIC wbc_hal wbc_stand wbc_controller wbc_app_params wbc_sensor_log wbc_model_api ${MUJOCO_LIBRARY})
target_compile_definitions(wbc_sim PRIVATE WBC_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
if(WBC_PUBLISHED_MODELS)
  target_compile_definitions(wbc_sim PRIVATE WBC_SHARED_MODELS_DIR="${WBC_SHARED_MODELS_DIR}")
endif()
if(TARGET wbc_robots)
  target_link_libraries(wbc_sim PUBLIC wbc_robots)
  target_compile_definitions(wbc_sim PRIVATE WBC_HAVE_ROBOTS=1)
endif()
wbc_warnings(wbc_sim)

add_executable(wbc-sim main.cpp)
target_link_libraries(wbc-sim PRIVATE wbc_sim)
wbc_warnings(wbc-sim)

# wbc-plot LOG.csv OUTDIR: Figure-9-style PNGs from a wbc-sim log (python3-matplotlib).
configure_file(wbc-plot.in ${CMAKE_BINARY_DIR}/wbc-plot @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)

# wbc-table3 LOG.csv: the paper's Table 3 (tracking errors of the Figure 9 experiment).
add_executable(wbc-table3 tools/wbc_table3.cpp)
wbc_warnings(wbc-table3)

# wbc-suite: the rough-terrain scenario suite (issue 8) over wbc-sim runs; table + md + JSON.
add_executable(wbc-suite tools/wbc_suite.cpp)
wbc_warnings(wbc-suite)
if(WBC_PUBLISHED_MODELS)
  target_compile_definitions(wbc-suite PRIVATE WBC_PUBLISHED_MODELS=1)
endif()
add_dependencies(wbc-suite wbc-sim)

# The joint-driver emulator (issue 9): MuJoCo robot behind MIT-mode CAN drivers.
if(TARGET wbc_can AND TARGET wbc_app_hardware)
  add_subdirectory(can_emulator)
endif()
