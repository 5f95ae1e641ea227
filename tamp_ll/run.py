"""The one entry point: `python -m tamp_ll.run experiment=<name> [overrides]`."""

from __future__ import annotations

import os
import signal
import sys

# pyperplan's hFF iterates sets of strings, so its skeletons (and every count after them) depend
# on Python's hash seed: a run re-executes itself once with the seed pinned, unless the user set
# one. Joblib and worker processes inherit it. (`make test` pins the same value.)
HASH_SEED = "0"


def pin_hash_seed() -> None:
    """Re-execute this process with PYTHONHASHSEED pinned (same pid, same arguments)."""
    if os.environ.get("PYTHONHASHSEED", "random") != "random":
        return
    os.environ["PYTHONHASHSEED"] = HASH_SEED
    sys.stdout.flush()
    os.execv(sys.executable, [sys.executable, *sys.orig_argv[1:]])


EXIT_INTERRUPTED = 130


def interrupted_before_start() -> None:
    """A signal during start-up (the imports take seconds): one line, exit 130."""
    print("interrupted before the run started", file=sys.stderr)
    os._exit(EXIT_INTERRUPTED)  # nothing is written yet; skip the half-imported teardown


def _signal_before_start(signum: int, frame: object) -> None:
    """Until the run's own handlers are in: nothing is written yet, so just leave."""
    interrupted_before_start()


if __name__ == "__main__":
    # First of all, and through the seconds of imports below: nothing is written yet, so a
    # signal leaves at once with one line and exit 130. (The run's own handlers raise at the
    # signal's point, and one raised inside the import machinery is printed, not raised.)
    for early in (signal.SIGINT, signal.SIGTERM):
        signal.signal(early, _signal_before_start)
    pin_hash_seed()

try:
    from tamp_ll.config.schema import register_schemas
    from tamp_ll.experiments.launch import main

    # Schemas and the `${run_id:}` resolver must exist before Hydra composes (joblib workers).
    register_schemas()
except KeyboardInterrupt:
    interrupted_before_start()

if __name__ == "__main__":
    main()  # which installs the run's own handlers before anything is written
