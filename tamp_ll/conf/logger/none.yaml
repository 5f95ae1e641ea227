# metrics.jsonl and summary.json only.
_target_: tamp_ll.experiments.loggers.no_logger
