"""Run configuration: the typed schema (ConfigStore) and loading config options by name."""
