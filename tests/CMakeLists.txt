# Tests mirror the source layout; each folder is one component's tests.
foreach(dir server/sim server/daemon server/reliability server/security client agent/nn agent python scripts docker)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
