# The greedy planner (`svc-agent --algo greedy`): a pure library, no network and no simulator,
# so it is tested in-process against svc::sim and driven over the wire by svc-agent alike.
add_library(svc_planner STATIC src/greedy_planner.cc)
add_library(svc::planner ALIAS svc_planner)
target_include_directories(svc_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(svc_planner PUBLIC svc_vocabulary PRIVATE svc_warnings)
set_target_properties(svc_planner PROPERTIES POSITION_INDEPENDENT_CODE ON)
