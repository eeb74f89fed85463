# firmware/qp: fixed-size dense active-set QP solver (issue 3). Header-only templates;
# the small library instantiates the S1 / S3 shapes under the firmware flags
# (-fno-exceptions -fno-rtti, warnings as errors) so the embedded build checks them.
add_library(wbc_qp STATIC src/qp_instances.cpp)
target_include_directories(wbc_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_qp PUBLIC Eigen3::Eigen)
wbc_embedded(wbc_qp)

# Host-only: text instance loader (std::vector, iostreams) and the wbc-qp tool.
if(WBC_HOST_TOOLS OR WBC_BUILD_TESTS)
  add_library(wbc_qp_io STATIC io/qp_io.cpp)
  target_include_directories(wbc_qp_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(wbc_qp_io PUBLIC wbc_qp)
  wbc_warnings(wbc_qp_io)
endif()
if(WBC_HOST_TOOLS)
  add_executable(wbc-qp tools/wbc_qp_main.cpp)
  target_link_libraries(wbc-qp PRIVATE wbc_qp_io)
  wbc_warnings(wbc-qp)
endif()
