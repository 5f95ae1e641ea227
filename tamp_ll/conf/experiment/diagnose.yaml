# @package _global_
# Probe a trained bank's mixture: does its aux error pick the component whose proposal
# works? Plans evaluation problems with the mixture and probes every component at every call.
#   python -m tamp_ll.run experiment=diagnose domain=books diagnose.bank_checkpoint=<bank.pt>
# Writes diagnostics.json and diagnostics.md. Settings: DiagnoseConfig (config/schema.py).
defaults:
  - override /sampler: mixture
runner: tamp_ll.experiments.diagnose
diagnose: {}
