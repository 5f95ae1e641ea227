# Also metrics.csv in the run directory (Lightning's CSVLogger): records and fit loss curves.
_target_: tamp_ll.experiments.loggers.csv_logger
