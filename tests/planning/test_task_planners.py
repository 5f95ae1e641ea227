"""PDDL generation and the two skeleton backends on a books task."""

import numpy as np
import pytest

from tamp_ll.experiments.common import load_domain
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.planning.pddl import domain_pddl, problem_pddl
from tamp_ll.planning.task_planners import (
    FastDownwardPlanner,
    PyperplanPlanner,
    make_task_planner,
    parse_plan_line,
)


@pytest.fixture(scope="module")
def books_task():
    domain = load_domain("books")
    return domain, domain.sample_task(np.random.default_rng(3))


def test_pddl_text_declares_types_predicates_and_goal(books_task):
    domain, task = books_task
    text = domain_pddl(domain.name, domain.types, domain.predicates, domain.operators)
    assert "book - movable" in text and "movable - entity" in text and "shelf - container" in text
    assert "(:action pick" in text and "(:action place" in text and "(:action navigateto" in text
    problem = problem_pddl(domain.name, task.objects, domain.abstract(task.init), task.goal)
    num_books = sum(o.type.name == "book" for o in task.objects)
    assert problem.count("(in book") == num_books
    assert "(handempty)" in problem


def test_both_backends_return_skeletons_of_equal_length(books_task):
    domain, task = books_task
    num_books = sum(o.type.name == "book" for o in task.objects)
    lengths = {}
    for backend in (PyperplanPlanner(), FastDownwardPlanner()):
        planner = SeSamEPlanner(domain, PlannerConfig(), backend=backend)
        skeleton = planner.skeletons(task).get(0)
        assert skeleton is not None
        lengths[backend.name] = len(skeleton)
        # Navigate / Pick / Navigate / Place per book.
        controllers = [op.controller.name for op in skeleton]
        assert controllers == ["NavigateTo", "Pick", "NavigateTo", "Place"] * num_books
    assert lengths["pyperplan"] == lengths["fast_downward"] == 4 * num_books


def test_backends_report_unsolvable_problems_as_none():
    domain_text = """(define (domain d) (:requirements :strips)
      (:predicates (p) (q)) (:action a :parameters () :precondition (and (p)) :effect (and (q))))"""
    problem_text = "(define (problem x) (:domain d) (:objects) (:init) (:goal (and (q))))"
    assert PyperplanPlanner().solve(domain_text, problem_text) is None
    assert FastDownwardPlanner().solve(domain_text, problem_text) is None


def test_plan_line_parsing_and_unknown_backend():
    assert parse_plan_line("(place book0 shelf)") == ("place", ("book0", "shelf"))
    with pytest.raises(ValueError, match="unknown planner.task_planner"):
        make_task_planner("astar")
