# @package _global_
# Probe a trained bank's mixture: does its aux error pick the component whose proposal
# works? Plans evaluation problems with the mixture and probes every component at every call.
#   python -m tamp_ll.run experiment=diagnose domain=books diagnose.bank_checkpoint=<bank.pt>
# Also: planning's dead-end state rate per controller, and after each valid probed NavigateTo
# proposal whether base-sampler draws (diagnose.next_step_probe_draws, own generator, not
# counted in planning's samples) find the next step feasible.
# Writes diagnostics.json and diagnostics.md. Settings: DiagnoseConfig (config/schema.py).
defaults:
  - override /sampler: mixture
runner: tamp_ll.experiments.diagnose
diagnose: {}
