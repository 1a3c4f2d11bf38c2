"""Measuring policies and the environment: jump batches, evaluation sets and plots, the flat
feasible region, zero-shot transfer, environment throughput."""
