# Also a metrics.csv in the run directory.
_target_: tamp_ll.experiments.loggers.CsvLogger
filename: metrics.csv
