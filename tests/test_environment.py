"""The pins are consistent: constraints.txt is the single source, and pyproject.toml,
environment.yml and the build-system requirements agree with it."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)(\[[^\]]*\])?\s*==\s*([^\s;#]+)\s*$")
NAME = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)")


def canonical(name: str) -> str:
    """PEP 503 normalized project name."""
    return re.sub(r"[-_.]+", "-", name).lower()


def read_constraints() -> dict[str, str]:
    pins: dict[str, str] = {}
    for lineno, raw in enumerate((ROOT / "constraints.txt").read_text().splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        match = PIN.match(line)
        assert match, f"constraints.txt:{lineno}: expected 'name==version', found {raw!r}"
        name = canonical(match.group(1))
        assert name not in pins, f"constraints.txt:{lineno}: {name} pinned twice"
        pins[name] = match.group(3)
    return pins


def read_pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def requirement_name(req: str) -> str:
    match = NAME.match(req.strip())
    assert match, f"cannot parse requirement {req!r}"
    return canonical(match.group(1))


def pyproject_requirements() -> dict[str, list[str]]:
    """All direct requirements of pyproject.toml, by group ('' = runtime)."""
    project = read_pyproject()["project"]
    groups = {"": list(project.get("dependencies", []))}
    groups.update(project.get("optional-dependencies", {}))
    return groups


def environment_pip_section() -> list[str]:
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    sections = [d["pip"] for d in env["dependencies"] if isinstance(d, dict) and "pip" in d]
    assert len(sections) == 1, "environment.yml needs exactly one pip: section"
    return [str(item).strip() for item in sections[0]]


def test_constraints_are_exact_pins():
    pins = read_constraints()
    assert len(pins) > 100, f"constraints.txt looks truncated: {len(pins)} pins"


def test_every_pyproject_dependency_is_pinned():
    pins = read_constraints()
    missing = [
        f"{req!r} (extra {group or 'runtime'})"
        for group, reqs in pyproject_requirements().items()
        for req in reqs
        if requirement_name(req) not in pins
    ]
    assert not missing, f"pyproject.toml dependencies without a pin in constraints.txt: {missing}"


def test_build_system_requirements_match_constraints():
    pins = read_constraints()
    for req in read_pyproject()["build-system"]["requires"]:
        match = PIN.match(req)
        assert match, f"[build-system] requires must be exact pins, found {req!r}"
        name, version = canonical(match.group(1)), match.group(3)
        assert name in pins, f"build requirement {name} has no pin in constraints.txt"
        assert version == pins[name], (
            f"build requirement {name}: pyproject.toml pins {version}, "
            f"constraints.txt pins {pins[name]}"
        )


def test_installer_pins_present():
    pins = read_constraints()
    for tool in ("pip", "setuptools", "wheel"):
        assert tool in pins, f"constraints.txt must pin {tool} (used by the Makefile / build)"


def test_environment_yml_pins_equal_constraints():
    pins = read_constraints()
    seen = set()
    for item in environment_pip_section():
        if item.startswith("-c "):
            assert item.split(None, 1)[1] == "constraints.txt", f"unexpected {item!r}"
            continue
        if item.startswith("-e "):
            assert item.split(None, 1)[1].split("[", 1)[0] == ".", f"unexpected {item!r}"
            continue
        match = PIN.match(item)
        assert match, f"environment.yml pip entry must be 'name==version', found {item!r}"
        name, version = canonical(match.group(1)), match.group(3)
        assert name in pins, f"environment.yml pins {name}, which constraints.txt does not"
        assert version == pins[name], (
            f"{name}: environment.yml pins {version}, constraints.txt pins {pins[name]}"
        )
        seen.add(name)
    direct = {requirement_name(r) for reqs in pyproject_requirements().values() for r in reqs}
    missing = sorted(direct - seen)
    assert not missing, f"pyproject.toml dependencies missing from environment.yml: {missing}"


def test_environment_yml_python_matches_requires_python():
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    pythons = [d for d in env["dependencies"] if isinstance(d, str) and d.startswith("python")]
    assert pythons == ["python=3.11"], f"expected python=3.11, found {pythons}"
    assert read_pyproject()["project"]["requires-python"] == ">=3.11,<3.12"


def test_editable_install_uses_all_extras():
    extras = set(read_pyproject()["project"]["optional-dependencies"])
    (editable,) = [i for i in environment_pip_section() if i.startswith("-e ")]
    listed = set(re.search(r"\[([^\]]*)\]", editable).group(1).split(","))
    makefile = (ROOT / "Makefile").read_text()
    make_extras = set(re.search(r"^EXTRAS \?= (.+)$", makefile, re.M).group(1).split(","))
    wanted = extras - {"bench"}
    assert wanted <= listed, f"environment.yml -e . lacks extras {sorted(wanted - listed)}"
    assert wanted <= make_extras, f"Makefile EXTRAS lacks {sorted(wanted - make_extras)}"
