"""pybullet household families (BEHAVIOR-style, paper §5.2); see docs/household.md."""


def _import_pybullet_quietly() -> None:
    """Import pybullet with its build-time banner (C code, on fd 2) sent to /dev/null.

    Every household module imports pybullet after this package's __init__, so an error
    about a household config stays one line on stderr.
    """
    import os
    import sys

    sys.stderr.flush()
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet  # noqa: F401 - cached in sys.modules for the household modules
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


_import_pybullet_quietly()
