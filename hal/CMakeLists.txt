# hal/: the hardware boundary. Eigen + std + Linux headers only; cross-compiles bare.
add_library(wbc_hal INTERFACE)
target_include_directories(wbc_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_hal INTERFACE wbc_model_api)
