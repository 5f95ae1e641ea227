"""The config files name the same domains as tamp_ll/domains/registry.py, in its order."""

from importlib.resources import files

import yaml

from tamp_ll.domains import registry
from tamp_ll.domains.household.suite import FAMILIES

CONF = files("tamp_ll.conf")


def yaml_names(folder: str) -> set[str]:
    return {f.name[:-5] for f in CONF.joinpath(folder).iterdir() if f.name.endswith(".yaml")}


def suite_members(path: str) -> list[str]:
    """The member names of a suite config's defaults list, in order."""
    defaults = yaml.safe_load(CONF.joinpath(path).read_text())["defaults"]
    entries = [next(iter(d)) for d in defaults if isinstance(d, dict)]
    return [e.rsplit("members.", 1)[1] for e in entries if "members." in e]


def test_suite_configs_list_the_registry_members_in_order():
    assert suite_members("domain/suite_2d.yaml") == list(registry.PLANAR_MEMBERS)
    assert suite_members("domain/household_suite.yaml") == list(registry.HOUSEHOLD_FAMILIES)


def test_every_named_domain_has_its_config_files():
    domains = yaml_names("domain")
    assert set(registry.PLANAR_MEMBERS) | set(registry.VISUALIZATION_DOMAINS) <= domains
    assert yaml_names("household_family") == set(registry.HOUSEHOLD_FAMILIES)
    assert yaml_names("domain/household") == set(registry.HOUSEHOLD_FAMILIES)
    assert FAMILIES == registry.HOUSEHOLD_FAMILIES


def test_the_makefile_lists_come_from_the_registry(capsys):
    registry.main(["household"])
    assert capsys.readouterr().out.strip().split(",") == registry.household_domain_options()
    registry.main(["planar"])
    assert capsys.readouterr().out.strip() == "books,cups,boxes,sticks,blocks"
