# hal/: the hardware boundary. Eigen + std + Linux headers only; cross-compiles bare.
# wbc_hal: SensorData / ActuatorCommand / Hal lifecycle (hal.hpp). A future
# hal/can/ adds the SocketCAN transport and driver codecs.
add_library(wbc_hal STATIC hal.cpp)
target_include_directories(wbc_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_hal PUBLIC wbc_model_api)
wbc_embedded(wbc_hal)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/can/CMakeLists.txt)
  add_subdirectory(can)
endif()
