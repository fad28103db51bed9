# The agents (svc_agents): the Agent interface, the algorithms, the training and evaluation
# loops and the --algo registry. They reach the environment only through svc_client.
add_library(svc_agents STATIC
  src/parameters.cc
  src/features.cc
  src/observation_queries.cc
  src/categorical.cc
  src/registry.cc
  src/builtin_agents.cc
  src/random_agent.cc
  src/compass_agent.cc
  src/action_shaping.cc
  src/replay_memory.cc
  src/svc_a2c_networks.cc
  src/svc_a2c.cc
  src/side_thread.cc
  src/on_policy_actor_critic.cc
  src/isolation_shaping.cc
  src/a2c.cc
  src/ppo.cc
  src/on_policy_rollout.cc
  src/rollout_layers.cc
  src/bumper_input.cc
  src/reinforce.cc
  src/returns.cc
  src/resilient_vector_env.cc
  src/trainer.cc
  src/evaluator.cc
  src/greedy_agent.cc
)
add_library(svc::agents ALIAS svc_agents)
target_include_directories(svc_agents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(svc_agents PUBLIC svc_nn svc_client Threads::Threads PRIVATE svc_planner
  svc_warnings)
