# Tests mirror the source layout; each folder is one component's tests.
foreach(dir process server/sim server/daemon server/reliability server/security client agent/nn agent scripts docker docs)
  add_subdirectory(${dir})
endforeach()
