"""The names of the domains, in one place: planar suite members and household families.

The config files repeat them where Hydra needs them (`conf/domain/suite_2d.yaml`,
`conf/domain/household_suite.yaml`, `conf/domain/household/`, `conf/household_family/`);
tests/domains/test_registry.py checks that they agree with this module.
`python -m tamp_ll.domains.registry planar|household` prints a comma-separated list (the
Makefile's sweeps).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

# The five planar domains of the paper, in its order: the members of suite_2d.
PLANAR_MEMBERS = ("books", "cups", "boxes", "sticks", "blocks")
# Small planar domains for the visualizations (paper Figs. 2-3), not suite members.
VISUALIZATION_DOMAINS = ("push", "lshape")
# The ten BEHAVIOR-style household families, in the paper's order.
HOUSEHOLD_FAMILIES = (
    "boxing_books_up_for_storage",
    "collecting_aluminum_cans",
    "locking_every_door",
    "locking_every_window",
    "organizing_file_cabinet",
    "polishing_furniture",
    "putting_leftovers_away",
    "re_shelving_library_books",
    "throwing_away_leftovers",
    "unpacking_suitcase",
)
HOUSEHOLD_PREFIX = "household/"  # domain=household/<family>: the family with household budgets


def household_domain_options() -> list[str]:
    """The `domain=` options of the household families (`household/<family>`)."""
    return [HOUSEHOLD_PREFIX + name for name in HOUSEHOLD_FAMILIES]


LISTS = {"planar": list(PLANAR_MEMBERS), "household": household_domain_options()}


def main(argv: Sequence[str] | None = None) -> None:
    """Print one list, comma-separated (`planar` or `household`)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 1 or args[0] not in LISTS:
        print(f"usage: python -m tamp_ll.domains.registry {'|'.join(LISTS)}", file=sys.stderr)
        sys.exit(2)
    print(",".join(LISTS[args[0]]))


if __name__ == "__main__":
    main()
