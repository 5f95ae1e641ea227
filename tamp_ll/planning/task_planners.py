"""Skeleton backends: pyperplan in process, Fast Downward through its driver."""

from __future__ import annotations

import importlib.util
import logging
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Protocol

# A plan as (operator name, argument names), all lowercase as PDDL planners report them.
PlanText = list[tuple[str, tuple[str, ...]]]


class TaskPlannerError(RuntimeError):
    """The symbolic planner crashed or could not be run."""


class TaskPlanner(Protocol):
    """Solves a PDDL problem; returns None when it proves there is no plan."""

    name: str

    def solve(self, domain_text: str, problem_text: str) -> PlanText | None:
        """Plan for the problem."""
        ...


def parse_plan_line(line: str) -> tuple[str, tuple[str, ...]]:
    """Parse `(pick book0)` into ('pick', ('book0',))."""
    tokens = line.strip().strip("()").split()
    return tokens[0].lower(), tuple(t.lower() for t in tokens[1:])


@contextmanager
def _quiet_logging():
    # pyperplan logs every search through the root logger, which Hydra sets to INFO.
    previous = logging.root.manager.disable
    logging.disable(logging.INFO)
    try:
        yield
    finally:
        logging.disable(previous)


class PyperplanPlanner:
    """Greedy best-first search with hFF, in process (about 6 ms a call)."""

    name = "pyperplan"

    def solve(self, domain_text: str, problem_text: str) -> PlanText | None:
        """Plan with pyperplan's GBF + hFF."""
        from pyperplan import grounding
        from pyperplan.heuristics.relaxation import hFFHeuristic
        from pyperplan.pddl.parser import Parser
        from pyperplan.search import greedy_best_first_search

        with _quiet_logging():
            parser = Parser(None)
            parser.domInput = domain_text
            parser.probInput = problem_text
            pddl_domain = parser.parse_domain(read_from_file=False)
            pddl_problem = parser.parse_problem(pddl_domain, read_from_file=False)
            task = grounding.ground(pddl_problem)
            # Grounding iterates over sets, so the operator order (and with it GBF's
            # tie-breaking) depends on the hash seed; sorting makes plans reproducible.
            task.operators = sorted(task.operators, key=lambda op: op.name)
            plan = greedy_best_first_search(task, hFFHeuristic(task))
        if plan is None:
            return None
        return [parse_plan_line(op.name) for op in plan]


def fast_downward_driver() -> Path:
    """Path of the `fast-downward.py` driver shipped by the up-fast-downward wheel."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise TaskPlannerError("up-fast-downward is not installed")
    driver = Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"
    if not driver.exists():
        raise TaskPlannerError(f"Fast Downward driver not found at {driver}")
    return driver


# Fast Downward exit codes meaning "no plan exists" (translator or search proved it).
_FD_UNSOLVABLE = {10, 11, 12}


class FastDownwardPlanner:
    """Fast Downward `lama-first`; each call works in its own temporary directory."""

    name = "fast_downward"

    def __init__(self, alias: str = "lama-first", timeout_s: float = 120.0) -> None:
        self.alias = alias
        self.timeout_s = timeout_s
        self.driver = fast_downward_driver()

    def solve(self, domain_text: str, problem_text: str) -> PlanText | None:
        """Plan with Fast Downward; parallel runs never share a file."""
        with tempfile.TemporaryDirectory(prefix="tamp_ll_fd_") as tmp:
            tmp_path = Path(tmp)
            (tmp_path / "domain.pddl").write_text(domain_text)
            (tmp_path / "problem.pddl").write_text(problem_text)
            plan_file = tmp_path / "plan.txt"
            cmd = [
                sys.executable,
                str(self.driver),
                "--plan-file",
                str(plan_file),
                "--sas-file",
                str(tmp_path / "output.sas"),
                "--alias",
                self.alias,
                "domain.pddl",
                "problem.pddl",
            ]
            try:
                proc = subprocess.run(
                    cmd, cwd=tmp, capture_output=True, text=True, timeout=self.timeout_s
                )
            except subprocess.TimeoutExpired as exc:
                raise TaskPlannerError(f"Fast Downward timed out after {self.timeout_s}s") from exc
            if proc.returncode in _FD_UNSOLVABLE:
                return None
            if proc.returncode != 0 or not plan_file.exists():
                tail = (proc.stdout + proc.stderr).strip().splitlines()[-3:]
                raise TaskPlannerError(
                    f"Fast Downward failed (exit {proc.returncode}): {' | '.join(tail)}"
                )
            lines = [ln for ln in plan_file.read_text().splitlines() if ln.startswith("(")]
        return [parse_plan_line(ln) for ln in lines]


TASK_PLANNERS = {"pyperplan": PyperplanPlanner, "fast_downward": FastDownwardPlanner}


def make_task_planner(name: str) -> TaskPlanner:
    """Build a backend by name."""
    if name not in TASK_PLANNERS:
        raise ValueError(
            f"unknown planner.task_planner '{name}' (choose from: {', '.join(TASK_PLANNERS)})"
        )
    return TASK_PLANNERS[name]()
