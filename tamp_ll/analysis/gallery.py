"""Render one seeded problem per domain: `python -m tamp_ll.analysis.gallery --out DIR`.

`--household` renders the ten household families instead (docs/household/).

Each domain is built from its config file (`conf/domain/<name>.yaml`, the calibrated values),
and the picture shows problem 0 of `experiment=solve seed=<seed>`: the same initial state.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from tamp_ll.config.loading import load_domain
from tamp_ll.core.io import outputs_line
from tamp_ll.core.seeding import problem_rngs
from tamp_ll.domains.planar.render import render_planar
from tamp_ll.domains.planar.world import PlanarDomain
from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES, PLANAR_MEMBERS, VISUALIZATION_DOMAINS

GALLERY_DOMAINS = (*PLANAR_MEMBERS, *VISUALIZATION_DOMAINS)
GALLERY_DPI = 90


def render_gallery(
    out: Path, seed: int = 0, names: Sequence[str] = GALLERY_DOMAINS, dpi: int = GALLERY_DPI
) -> list[Path]:
    """Write `<out>/<domain>.png` for each domain; returns the paths."""
    paths = []
    for name in names:
        domain = load_domain(name)
        assert isinstance(domain, PlanarDomain)
        task = domain.sample_task(problem_rngs(seed, 0)[0])
        path = out / f"{name}.png"
        render_planar(domain, task.init, path, dpi=dpi)
        paths.append(path)
    return paths


def render_household_gallery(out: Path, seed: int = 0) -> list[Path]:
    """Write `<out>/<family>.png` of problem 0 of each household family; returns the paths."""
    paths = []
    for name in HOUSEHOLD_FAMILIES:
        domain = load_domain(f"household/{name}")
        task = domain.sample_task(problem_rngs(seed, 0)[0])
        path = out / f"{name}.png"
        domain.render(task.init, path)
        domain.close()
        paths.append(path)
    return paths


def main(argv: Sequence[str] | None = None) -> None:
    """Parse arguments and render."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/gallery"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dpi", type=int, default=GALLERY_DPI)
    parser.add_argument("--domains", nargs="+", default=list(GALLERY_DOMAINS))
    parser.add_argument("--household", action="store_true", help="the household families")
    args = parser.parse_args(argv)
    if args.household:
        paths = render_household_gallery(args.out, args.seed)
    else:
        paths = render_gallery(args.out, args.seed, args.domains, args.dpi)
    print(outputs_line(args.out, [Path(p).name for p in paths]))


if __name__ == "__main__":
    main()
