# svc-agent: train and evaluate any registered agent against one or several svc-servers.
find_package(CLI11 REQUIRED)

add_library(svc_agent_cli STATIC train.cc eval.cc film.cc run_setup.cc summary.cc
  training_checkpoint.cc training_log.cc)
target_include_directories(svc_agent_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(svc_agent_cli PUBLIC svc_agents PRIVATE svc_record svc_warnings)

add_executable(svc-agent main.cc)
target_link_libraries(svc-agent PRIVATE svc_agent_cli svc_process_id CLI11::CLI11 svc_warnings)
install(TARGETS svc-agent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
