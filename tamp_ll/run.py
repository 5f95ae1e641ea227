"""The one entry point: `python -m tamp_ll.run experiment=<name> [overrides]`."""

from __future__ import annotations

from tamp_ll.config.schema import register_schemas
from tamp_ll.experiments.launch import main

# Schemas and the `${run_id:}` resolver must exist before Hydra composes (joblib workers too).
register_schemas()

if __name__ == "__main__":
    main()
