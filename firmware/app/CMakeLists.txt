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
