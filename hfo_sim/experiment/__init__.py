"""The experiment runner: configurations, one run of a protocol, sweeps, result files."""
