"""pronk training package: guided RL for one-action omnidirectional jumps (Go1, Aliengo).

Run as ``python -m train <command>`` from the project venv; see train/README.md.
"""
