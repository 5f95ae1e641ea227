# A wandb run under <run dir>/wandb (records, fit loss curves, figures); offline unless logger.mode=online.
_target_: tamp_ll.experiments.loggers.wandb_logger
project: tamp_ll
mode: offline     # offline | online | disabled
name: null
group: null
tags: []
