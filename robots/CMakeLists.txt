# robots/: one generated model library per robot, and the registry that maps a
# robot name to its generated model (wbc_robots).
wbc_generate_model(NAME hyq URDF ${CMAKE_CURRENT_SOURCE_DIR}/hyq/hyq.urdf FEET LF_foot,RF_foot,LH_foot,RH_foot)
wbc_generate_model(NAME anymal URDF ${CMAKE_CURRENT_SOURCE_DIR}/anymal/anymal.urdf FEET LF_foot,RF_foot,LH_foot,RH_foot)

add_library(wbc_robots STATIC registry.cpp)
target_include_directories(wbc_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_robots PUBLIC wbc_model_hyq wbc_model_anymal)
wbc_embedded(wbc_robots)

# Published descriptions (issue 8): ../shared/models/ holds unmodified URDFs of
# the real HyQ and ANYmal B for validation (not part of this project, not
# copied here). On a host double build where the directory exists, their
# generated models are registered as "pub_hyq" and "pub_anymal_b" so wbc-sim
# and wbc-suite can run the controller on descriptions nobody here wrote. The
# cross build (WBC_HOST_TOOLS off) and the float build never include them.
set(WBC_SHARED_MODELS_DIR ${PROJECT_SOURCE_DIR}/../shared/models CACHE PATH
    "Published robot descriptions to validate the generator and controller on (optional)")
set(_pub_default OFF)
if(WBC_HOST_TOOLS AND NOT CMAKE_CROSSCOMPILING AND NOT WBC_USE_FLOAT
   AND EXISTS ${WBC_SHARED_MODELS_DIR}/hyq/hyq.urdf
   AND EXISTS ${WBC_SHARED_MODELS_DIR}/anymal_b/anymal_b.urdf)
  set(_pub_default ON)
endif()
option(WBC_PUBLISHED_MODELS "Register pub_hyq / pub_anymal_b from WBC_SHARED_MODELS_DIR (host only)"
       ${_pub_default})
if(WBC_PUBLISHED_MODELS)
  if(NOT WBC_HOST_TOOLS OR CMAKE_CROSSCOMPILING OR WBC_USE_FLOAT)
    message(FATAL_ERROR "WBC_PUBLISHED_MODELS is for the host double build only")
  endif()
  # Feet by name: the published foot links (example-robot-data naming).
  wbc_generate_model(NAME pub_hyq URDF ${WBC_SHARED_MODELS_DIR}/hyq/hyq.urdf
                     FEET lf_foot,rf_foot,lh_foot,rh_foot)
  wbc_generate_model(NAME pub_anymal_b URDF ${WBC_SHARED_MODELS_DIR}/anymal_b/anymal_b.urdf
                     FEET LF_FOOT,RF_FOOT,LH_FOOT,RH_FOOT)
  # PRIVATE: only registry.cpp sees the generated headers and the define, so the
  # compile commands of everything else that links wbc_robots stay the same.
  target_link_libraries(wbc_robots PRIVATE wbc_model_pub_hyq wbc_model_pub_anymal_b)
  target_compile_definitions(wbc_robots PRIVATE WBC_PUBLISHED_MODELS=1)
  message(STATUS "robots: published models pub_hyq, pub_anymal_b from ${WBC_SHARED_MODELS_DIR}")
endif()
