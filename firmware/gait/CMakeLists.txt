add_library(wbc_gait STATIC gait_scheduler.cpp joint_range.cpp walking_pattern_generator.cpp)
target_include_directories(wbc_gait PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_gait PUBLIC wbc_model_api wbc_estimation)
wbc_embedded(wbc_gait)
