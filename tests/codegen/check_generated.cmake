# Fails if any generated model source uses dynamic-size Eigen types or the heap.
# -DLIST=<file holding a ;-list of generated files>
file(READ ${LIST} files)
string(STRIP "${files}" files)
if(NOT files)
  message(FATAL_ERROR "no generated files listed in ${LIST}")
endif()
foreach(f ${files})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "generated file missing: ${f}")
  endif()
  file(READ ${f} text)
  # "Dynamic[^s]": Eigen::Dynamic or a bare Dynamic size, not ModelDynamics.
  foreach(bad "Eigen::Dynamic" "Dynamic[^s]" "MatrixX" "VectorX" "std::vector" "std::string" "[^a-z_]new "
              "malloc" "for \\(" "while \\(")
    string(REGEX MATCH "${bad}" hit "${text}")
    if(hit)
      message(FATAL_ERROR "${f}: contains '${bad}' (generated code must be fixed-size, unrolled, heap-free)")
    endif()
  endforeach()
  message(STATUS "ok: ${f}")
endforeach()
