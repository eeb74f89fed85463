add_library(wbc_estimation STATIC estimation.cpp terrain_estimator.cpp)
target_include_directories(wbc_estimation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_estimation PUBLIC wbc_model_api)
wbc_embedded(wbc_estimation)
