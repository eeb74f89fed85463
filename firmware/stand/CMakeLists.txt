# firmware/stand: stand-in controller / stand-up phase (joint PD + four-feet
# weight compensation from the generated model). Eigen + std only.
add_library(wbc_stand STATIC stand_controller.cpp)
target_include_directories(wbc_stand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_stand PUBLIC wbc_model_api)
wbc_embedded(wbc_stand)
