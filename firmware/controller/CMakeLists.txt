add_library(wbc_controller STATIC controller.cpp)
target_include_directories(wbc_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_controller PUBLIC wbc_model_api wbc_estimation wbc_gait wbc_wbc wbc_stand wbc_hal)
wbc_embedded(wbc_controller)
