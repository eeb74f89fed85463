# firmware/: controller libraries (Eigen + std only, cross-compile bare) and,
# under app/, the deployment binary's start-up code.
add_library(wbc_model_api INTERFACE)
target_include_directories(wbc_model_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_model_api INTERFACE Eigen3::Eigen)
if(WBC_USE_FLOAT)
  target_compile_definitions(wbc_model_api INTERFACE WBC_USE_FLOAT=1)
endif()

# Each sub-room adds its own library; optional while the project grows.
foreach(room qp stand estimation gait wbc controller app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
