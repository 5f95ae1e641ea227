"""Render one seeded problem per planar domain: `python -m tamp_ll.analysis.gallery --out DIR`.

Each domain is built from its config file (`conf/domain/<name>.yaml`, the calibrated values),
and the picture shows problem 0 of `experiment=solve seed=<seed>`: the same initial state.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from hydra.utils import instantiate
from omegaconf import OmegaConf

from tamp_ll.domains.planar.render import render_planar
from tamp_ll.domains.planar.world import PlanarDomain
from tamp_ll.experiments.common import problem_rngs

CONF_DOMAIN_DIR = Path(__file__).resolve().parents[1] / "conf" / "domain"
GALLERY_DOMAINS = ("books", "cups", "boxes", "sticks", "blocks", "push", "lshape")
GALLERY_DPI = 90


def load_domain(name: str) -> PlanarDomain:
    """A planar domain built from its config file."""
    return instantiate(OmegaConf.load(CONF_DOMAIN_DIR / f"{name}.yaml"))


def render_gallery(
    out: Path, seed: int = 0, names: Sequence[str] = GALLERY_DOMAINS, dpi: int = GALLERY_DPI
) -> list[Path]:
    """Write `<out>/<domain>.png` for each domain; returns the paths."""
    paths = []
    for name in names:
        domain = load_domain(name)
        task = domain.sample_task(problem_rngs(seed, 0)[0])
        path = out / f"{name}.png"
        render_planar(domain, task.init, path, dpi=dpi)
        paths.append(path)
    return paths


def main(argv: Sequence[str] | None = None) -> None:
    """Parse arguments and render."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/gallery"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dpi", type=int, default=GALLERY_DPI)
    parser.add_argument("--domains", nargs="+", default=list(GALLERY_DOMAINS))
    args = parser.parse_args(argv)
    for path in render_gallery(args.out, args.seed, args.domains, args.dpi):
        print(path)


if __name__ == "__main__":
    main()
