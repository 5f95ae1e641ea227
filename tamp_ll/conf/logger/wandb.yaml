# A wandb run written under the run directory; offline unless you set logger.mode=online.
_target_: tamp_ll.experiments.loggers.WandbLogger
project: tamp_ll
mode: offline
name: null
group: null
tags: []
