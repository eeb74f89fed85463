# firmware/app: start-up code of the deployment binary and of wbc-sim (may allocate,
# may use yaml-cpp; never reached by the tick).
find_package(yaml-cpp REQUIRED)
add_library(wbc_app_params STATIC params_yaml.cpp)
target_include_directories(wbc_app_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_app_params PUBLIC wbc_model_api PRIVATE yaml-cpp)
wbc_warnings(wbc_app_params)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/operator/CMakeLists.txt)
  add_subdirectory(operator)
endif()

# firmware/app/rt: real-time set-up (mlockall, SCHED_FIFO, affinity, absolute-deadline
# periodic sleep) shared by wbc-timing and the deployment binary. Built like the
# firmware core (the periodic wait is on the loop path).
find_package(Threads REQUIRED)
add_library(wbc_rt STATIC rt/rt.cpp)
target_include_directories(wbc_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_rt PUBLIC Threads::Threads)
wbc_embedded(wbc_rt)

# firmware/app/sensor_log: the recorded controller inputs (format in sensor_log.hpp),
# written by wbc-sim --record-sensors, read by wbc-timing. Host and robot computer.
add_library(wbc_sensor_log STATIC sensor_log.cpp)
target_include_directories(wbc_sensor_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_sensor_log PUBLIC wbc_hal wbc_model_api)
wbc_warnings(wbc_sensor_log)

# wbc-timing: worst-case timing of the tick on recorded sensor logs, cyclictest-style
# wake-up latency, static memory figures (firmware/app/timing/). No MuJoCo, no urdfdom:
# part of the cross build. valgrind/callgrind.h is used when found (host: package valgrind).
add_executable(wbc-timing timing/wbc_timing.cpp)
target_link_libraries(wbc-timing PRIVATE wbc_controller wbc_robots wbc_app_params wbc_sensor_log
                                         wbc_rt)
wbc_warnings(wbc-timing)
# The report says which CPU the tick was compiled for (instruction counts depend on it).
target_compile_definitions(wbc-timing PRIVATE WBC_MARCH_STRING="${WBC_MARCH}")
# wbc-qp-sequence: a log's S1 problems re-solved by the solver alone (solver changes, issue 7).
add_executable(wbc-qp-sequence timing/wbc_qp_sequence.cpp)
target_link_libraries(wbc-qp-sequence PRIVATE wbc_controller wbc_robots wbc_app_params
                                              wbc_sensor_log)
wbc_warnings(wbc-qp-sequence)

# firmware/app/hardware_yaml: robots/<name>/hardware.yaml -> CanHalConfig (start-up only).
add_library(wbc_app_hardware STATIC hardware_yaml.cpp)
target_include_directories(wbc_app_hardware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_app_hardware PUBLIC wbc_hal_can_fw wbc_model_api PRIVATE yaml-cpp)
wbc_warnings(wbc_app_hardware)

# wbc-firmware: the deployment binary (controller on the CAN Hal at 1 kHz), and
# wbc-canlog: its candump -L CAN log decoded back to joint commands and replies.
if(TARGET wbc_can)
  add_library(wbc_app_canlog STATIC can_log.cpp)
  target_include_directories(wbc_app_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(wbc_app_canlog PUBLIC wbc_hal_can_fw)
  wbc_embedded(wbc_app_canlog)
  add_executable(wbc-canlog wbc_canlog.cpp)
  target_link_libraries(wbc-canlog PRIVATE wbc_app_canlog wbc_app_hardware wbc_robots)
  target_compile_definitions(wbc-canlog PRIVATE WBC_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
  wbc_warnings(wbc-canlog)
  add_executable(wbc-firmware wbc_firmware.cpp)
  target_link_libraries(wbc-firmware PRIVATE wbc_controller wbc_app_params wbc_app_hardware
                        wbc_hal_can_fw wbc_app_canlog wbc_can wbc_rt wbc_operator wbc_robots
                        Threads::Threads)
  target_compile_definitions(wbc-firmware PRIVATE WBC_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
  wbc_warnings(wbc-firmware)
endif()
