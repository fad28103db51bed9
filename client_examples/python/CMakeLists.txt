# The example agents stay in the source tree; tests run them from there.
set(SVC_RANDOM_AGENT_PY ${CMAKE_CURRENT_SOURCE_DIR}/random_agent.py CACHE INTERNAL "")
set(SVC_PPO_TORCH_PY ${CMAKE_CURRENT_SOURCE_DIR}/ppo_torch.py CACHE INTERNAL "")
install(PROGRAMS random_agent.py ppo_torch.py DESTINATION ${CMAKE_INSTALL_DATADIR}/svc/examples/python
  COMPONENT python)
