# robots/: one generated model library per robot, and the registry that maps a
# robot name to its generated model (wbc_robots).
wbc_generate_model(NAME hyq URDF ${CMAKE_CURRENT_SOURCE_DIR}/hyq/hyq.urdf FEET LF_foot,RF_foot,LH_foot,RH_foot)
wbc_generate_model(NAME anymal URDF ${CMAKE_CURRENT_SOURCE_DIR}/anymal/anymal.urdf FEET LF_foot,RF_foot,LH_foot,RH_foot)

add_library(wbc_robots STATIC registry.cpp)
target_include_directories(wbc_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_robots PUBLIC wbc_model_hyq wbc_model_anymal)
wbc_embedded(wbc_robots)
