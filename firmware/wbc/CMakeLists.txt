add_library(wbc_wbc STATIC tasks.cpp base_elimination.cpp wbc_solver.cpp)
target_include_directories(wbc_wbc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_wbc PUBLIC wbc_model_api wbc_estimation wbc_qp)
wbc_embedded(wbc_wbc)
