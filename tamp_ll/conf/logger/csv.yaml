# Also metrics.csv in the run directory (Lightning's CSVLogger; columns grow with new keys).
_target_: tamp_ll.experiments.loggers.csv_logger
