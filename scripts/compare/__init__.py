"""Helpers of scripts/compare_agents: statistics, the report, the figure and the runs."""
