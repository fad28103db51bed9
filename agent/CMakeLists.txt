# The agents: agent/nn (the Eigen network library), the algorithms and svc-agent. Filled in by the agents component.
