"""PDDL text for a domain's operators and a task's abstract problem."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from tamp_ll.core.structs import GroundAtom, LiftedAtom, Object, Operator, Predicate, Type


def _name(text: str) -> str:
    # PDDL is case-insensitive and pyperplan lowercases everything, so emit lowercase.
    return text.lower()


def _lifted(atom: LiftedAtom) -> str:
    args = "".join(f" ?{_name(v.name)}" for v in atom.variables)
    return f"({_name(atom.predicate.name)}{args})"


def _ground(atom: GroundAtom) -> str:
    args = "".join(f" {_name(o.name)}" for o in atom.objects)
    return f"({_name(atom.predicate.name)}{args})"


def _conjunction(parts: Sequence[str]) -> str:
    return "(and " + " ".join(parts) + ")" if parts else "(and)"


def all_types(types: Iterable[Type]) -> list[Type]:
    """The given types plus every ancestor, sorted by name."""
    found: dict[str, Type] = {}
    for t in types:
        node: Type | None = t
        while node is not None:
            found.setdefault(node.name, node)
            node = node.parent
    return [found[k] for k in sorted(found)]


def domain_pddl(
    name: str, types: Iterable[Type], predicates: Iterable[Predicate], operators: Iterable[Operator]
) -> str:
    """The PDDL domain definition."""
    type_lines = [
        f"{_name(t.name)} - {_name(t.parent.name) if t.parent else 'object'}"
        for t in all_types(types)
    ]
    pred_lines = []
    for p in sorted(predicates, key=lambda p: p.name):
        args = "".join(f" ?a{i} - {_name(t.name)}" for i, t in enumerate(p.types))
        pred_lines.append(f"({_name(p.name)}{args})")
    action_blocks = []
    for op in operators:
        params = " ".join(f"?{_name(v.name)} - {_name(v.type.name)}" for v in op.parameters)
        pre = _conjunction([_lifted(a) for a in sorted(op.preconditions)])
        eff = [_lifted(a) for a in sorted(op.add_effects)]
        eff += [f"(not {_lifted(a)})" for a in sorted(op.delete_effects)]
        action_blocks.append(
            f"  (:action {_name(op.name)}\n"
            f"    :parameters ({params})\n"
            f"    :precondition {pre}\n"
            f"    :effect {_conjunction(eff)})"
        )
    return (
        f"(define (domain {_name(name)})\n"
        "  (:requirements :strips :typing)\n"
        f"  (:types {' '.join(type_lines)})\n"
        f"  (:predicates {' '.join(pred_lines)})\n" + "\n".join(action_blocks) + "\n)\n"
    )


def problem_pddl(
    domain_name: str,
    objects: Iterable[Object],
    init: Iterable[GroundAtom],
    goal: Iterable[GroundAtom],
) -> str:
    """The PDDL problem definition."""
    objs = " ".join(f"{_name(o.name)} - {_name(o.type.name)}" for o in sorted(objects))
    init_text = " ".join(_ground(a) for a in sorted(init))
    goal_text = _conjunction([_ground(a) for a in sorted(goal)])
    return (
        f"(define (problem {_name(domain_name)}-problem)\n"
        f"  (:domain {_name(domain_name)})\n"
        f"  (:objects {objs})\n"
        f"  (:init {init_text})\n"
        f"  (:goal {goal_text}))\n"
    )
