"""`python -m tamp_ll.run --help`: the experiments, then the config groups a user picks from.

The help template (`hydra.help` in conf/config.yaml) reads two resolvers, registered by
`experiments/launch.py:main`: `${tamp_ll_experiments:}` lists each experiment with the
first sentence of its config file's header comment (the one place that describes it), and
`${tamp_ll_groups:}` lists Hydra's config groups without the internal ones."""

from __future__ import annotations

import re
import textwrap
from importlib import resources

from tamp_ll.config.loading import CONFIG_MODULE

# Groups other configs compose, never chosen on the command line: the ConfigStore's typed
# schemas, and the household families (chosen as domain=household/<family>).
HIDDEN_GROUPS = ("schema", "household_family")
HELP_WIDTH = 92
# A sentence ends at `.` or `?` before a capital, a backquote or the end; or at `;`.
_SENTENCE_END = re.compile(r"[.?](?=\s+[A-Z`(]|\s*$)|;(?=\s)")


def _loader():  # noqa: ANN202 - Hydra's ConfigLoader
    from hydra.core.global_hydra import GlobalHydra

    return GlobalHydra.instance().config_loader()


def config_groups() -> str:
    """`group: option, ...` per config group (nested ones too), internal groups left out."""
    loader = _loader()
    lines: list[str] = []

    def walk(parent: str) -> None:
        for child in sorted(loader.list_groups(parent)):
            name = f"{parent}/{child}" if parent else child
            if name.split("/")[0] in (*HIDDEN_GROUPS, "hydra"):
                continue
            options = sorted(loader.get_group_options(name))
            if options:
                line = f"{name}: {', '.join(options)}"
                lines.append(textwrap.fill(line, HELP_WIDTH, subsequent_indent="  "))
            walk(name)

    walk("")
    return "\n".join(lines)


def experiment_summary(name: str) -> str:
    """The first sentence of `conf/experiment/<name>.yaml`'s header comment ('' if none)."""
    path = resources.files(CONFIG_MODULE) / "experiment" / f"{name}.yaml"
    if not path.is_file():
        return ""  # an experiment added through hydra.searchpath
    words = []
    for line in path.read_text().splitlines():
        text = line[1:].strip()
        if text.startswith("@package"):
            continue
        if not line.startswith("#") or not text or line.startswith("#   "):
            break  # the config itself, a blank comment line or an example command
        words.append(text)
    paragraph = " ".join(words)
    end = _SENTENCE_END.search(paragraph)
    sentence = paragraph[: end.start() + 1] if end else paragraph
    return sentence.rstrip(";") + ("" if sentence.endswith((".", "?")) else ".")


def experiments() -> str:
    """Each experiment option with its one-sentence summary, wrapped."""
    names = sorted(_loader().get_group_options("experiment"))
    width = max(len(n) for n in names) + 2
    blocks = []
    for name in names:
        summary = experiment_summary(name) or "(no description)"
        blocks.append(
            textwrap.fill(
                summary,
                HELP_WIDTH,
                initial_indent=f"  {name:<{width}}",
                subsequent_indent=" " * (width + 2),
            )
        )
    return "\n".join(blocks)


def register_help_resolvers() -> None:
    """`${tamp_ll_experiments:}` and `${tamp_ll_groups:}` for the help template (idempotent)."""
    from omegaconf import OmegaConf

    for name, function in (("tamp_ll_experiments", experiments), ("tamp_ll_groups", config_groups)):
        if not OmegaConf.has_resolver(name):
            OmegaConf.register_new_resolver(name, function)
