# @package _global_
# Re-execute every solved plan of a solve run from its stored params (plans.jsonl) in a fresh
# world; per plan: re-executed to the same atoms, and the largest drift of any object over
# verify.drift_seconds of free simulation after the last step (0 by construction in the
# planar domains).
#   python -m tamp_ll.run experiment=verify verify.run_dir=<a solve run dir>
# Writes verify.json and verify.md. Settings: VerifyConfig (config/schema.py).
runner: tamp_ll.experiments.verify
verify: {}
