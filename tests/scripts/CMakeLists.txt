# scripts/compare_agents. Run by Debian's /usr/bin/python3, which has python3-matplotlib and
# python3-pil (the first python3 on PATH may be another build without them).
set(SVC_SYSTEM_PYTHON /usr/bin/python3)

# Its statistics, tables and figure, and the whole script on stand-in programs: no build needed.
add_test(NAME compare_agents.stand_ins
  COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_agents.py)
set_tests_properties(compare_agents.stand_ins PROPERTIES TIMEOUT 300)

# The statistics over training runs (IQM, stratified bootstrap, probability of improvement,
# performance profiles) against hand-computed values.
add_test(NAME compare_agents.aggregates
  COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_aggregates.py)
set_tests_properties(compare_agents.aggregates PROPERTIES TIMEOUT 120)

# Budgets, tasks and the STOP share: the command lines of a dry run on the real svc-agent
# (on the stand-ins when the agents are not built).
if(TARGET svc-agent)
  add_test(NAME compare_agents.budgets
    COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_budgets.py
            ${CMAKE_BINARY_DIR})
else()
  add_test(NAME compare_agents.budgets
    COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_budgets.py)
endif()
set_tests_properties(compare_agents.budgets PROPERTIES TIMEOUT 300)

# End to end on the real programs, on a tiny budget and map: the horizon task, and the full
# task with a two-stage curriculum and deterministic evaluation.
if(TARGET svc-server AND TARGET svc-agent)
  add_test(NAME compare_agents.end_to_end
    COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_end_to_end.py
            ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/compare_results)
  # The Python client (for the fallback film) lives in <build>/python once built.
  set_tests_properties(compare_agents.end_to_end PROPERTIES TIMEOUT 900)
endif()

# --cluster on a real Dask scheduler and two workers on loopback: the same compare.csv as a
# local run, a worker SIGKILLed mid-task, the scheduler lost. Label `cluster`: the sanitized
# pass of scripts/test.sh leaves it out (it tests the script's orchestration; the agents'
# code runs sanitized in their own tests).
if(TARGET svc-server AND TARGET svc-agent)
  add_test(NAME compare_agents.cluster
    COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_cluster.py
            ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/compare_cluster_results)
  set_tests_properties(compare_agents.cluster PROPERTIES TIMEOUT 900 LABELS cluster)
endif()
