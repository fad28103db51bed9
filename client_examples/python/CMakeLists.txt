# The example agent stays in the source tree; tests run it from there.
set(SVC_RANDOM_AGENT_PY ${CMAKE_CURRENT_SOURCE_DIR}/random_agent.py CACHE INTERNAL "")
install(PROGRAMS random_agent.py DESTINATION ${CMAKE_INSTALL_DATADIR}/svc/examples/python
  COMPONENT python)
