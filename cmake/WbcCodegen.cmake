# wbc_generate_model(NAME <name> URDF <file> [FEET LF,RF,LH,RH])
#
# Runs wbc-codegen on a URDF at build time and creates the static library
# wbc_model_<name> (generated header + source in the build tree). Editing the
# URDF or the generator re-runs it. For cross builds the generator is a host
# executable given by WBC_CODEGEN_EXECUTABLE.
function(wbc_generate_model)
  cmake_parse_arguments(G "" "NAME;URDF;FEET" "" ${ARGN})
  set(out_dir ${CMAKE_BINARY_DIR}/generated/${G_NAME})
  set(hdr ${out_dir}/wbc_model_${G_NAME}.hpp)
  set(src ${out_dir}/wbc_model_${G_NAME}.cpp)
  if(WBC_CODEGEN_EXECUTABLE)
    set(gen ${WBC_CODEGEN_EXECUTABLE})
    set(gen_dep ${WBC_CODEGEN_EXECUTABLE})
  else()
    set(gen $<TARGET_FILE:wbc-codegen>)
    set(gen_dep wbc-codegen)
  endif()
  set(feet_arg)
  if(G_FEET)
    set(feet_arg --feet ${G_FEET})
  endif()
  add_custom_command(
    OUTPUT ${hdr} ${src}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${gen} --urdf ${G_URDF} --name ${G_NAME} ${feet_arg} --out ${out_dir}
    DEPENDS ${G_URDF} ${gen_dep}
    COMMENT "wbc-codegen: ${G_NAME} from ${G_URDF}"
    VERBATIM)
  add_library(wbc_model_${G_NAME} STATIC ${src} ${hdr})
  target_include_directories(wbc_model_${G_NAME} PUBLIC ${out_dir})
  target_link_libraries(wbc_model_${G_NAME} PUBLIC wbc_model_api)
  wbc_embedded(wbc_model_${G_NAME})
endfunction()
