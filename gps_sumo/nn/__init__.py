"""The global neural-network policy (``global_policy.py``, torch) and its optimiser."""

GLOBAL_POLICY_FILE = "global_policy.pt"  # the network in a run folder, a plain torch file
