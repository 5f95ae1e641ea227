# @package _global_
# Re-execute every solved plan of a solve or lifelong run from its stored params (plans.jsonl)
# in a fresh world of the plan's own domain (a lifelong run's are in its domains.json); per
# plan: re-executed to the same atoms, the task regenerated from (seed, stream, index) where
# stored, and the largest drift of any object over verify.drift_seconds of free simulation
# after the last step (0 by construction in the planar domains); aggregates per domain.
#   python -m tamp_ll.run experiment=verify verify.run_dir=<a solve or lifelong run dir>
# Writes verify.json and verify.md. Settings: VerifyConfig (config/schema.py).
runner: tamp_ll.experiments.verify
verify: {}
