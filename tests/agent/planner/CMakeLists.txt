# The greedy planner against the simulator in-process: both libraries, no server.
if(TARGET svc_planner AND TARGET svc_sim)
  add_executable(svc_planner_tests planner_test_util.cc greedy_planner_test.cc)
  target_link_libraries(svc_planner_tests PRIVATE svc_planner svc_sim svc_warnings Catch2::Catch2WithMain)
  svc_catch_tests(svc_planner_tests)
endif()
