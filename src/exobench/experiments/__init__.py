"""Experiments: configs validated from YAML and the runs that write run directories."""
