# codegen/: the host tool wbc-codegen (URDF -> fixed-size model code).
# urdfdom's headers live in /usr/include (system headers); its library list
# already carries console_bridge, which the parser's error capture uses.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(wbc_codegen_lib STATIC quadruped_model.cpp tracer.cpp generate.cpp)
target_include_directories(wbc_codegen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_codegen_lib PUBLIC Eigen3::Eigen ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
wbc_warnings(wbc_codegen_lib)

add_executable(wbc-codegen main.cpp)
target_link_libraries(wbc-codegen PRIVATE wbc_codegen_lib)
wbc_warnings(wbc-codegen)
