"""The README is executed: its Python blocks run, its TOML blocks load, its two opening
commands are the ones CI runs, and the numbers it quotes are the ones computed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import flightopt
from flightopt.io import scenario

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_readme_opens_with_exactly_two_commands():
    first = re.match(r"# flightopt\n\n```\w*\n(.*?)```", README, flags=re.S)
    assert first, "the README must open with the command block right under its title"
    commands = [line for line in first.group(1).splitlines() if line.strip()]
    assert len(commands) == 2
    install_and_run, install_and_test = commands
    assert "pip install ." in install_and_run and "flightopt reproduce" in install_and_run
    assert "pytest" in install_and_test
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert install_and_test in ci.splitlines()


@pytest.mark.parametrize("code", _blocks("python"))
def test_readme_python_block_runs(code):
    exec(compile(code, "README.md", "exec"), {})


@pytest.mark.parametrize("text", _blocks("toml"))
def test_readme_scenario_block_loads(text):
    if text.lstrip().startswith("# examples/sweep_"):  # a sweep file, quoted
        from flightopt import sweep

        name = text.lstrip().splitlines()[0].removeprefix("# examples/")
        assert (ROOT / "examples" / name).read_text(encoding="utf-8").count("[grid]") == 1
        spec = sweep.from_dict(__import__("tomllib").loads(text), ROOT / "examples")
        assert spec.size == 1000
        return
    loaded = scenario.loads(text)
    assert flightopt.solve(loaded.problem).success


def test_readme_example_files_exist():
    for name in re.findall(r"`(soft_landing_\w+\.toml)`", README):
        assert (ROOT / "examples" / name).is_file(), name


def test_readme_quoted_infeasibility_messages_are_produced():
    from test_infeasible import CASES  # the scenarios behind the README's messages

    produced = [flightopt.solve(problem).message for problem, _ in CASES.values()]
    quoted = re.findall(
        r"\*([^*]+)\*",
        README.split("Neither needs a starting guess")[1].split("### Scenario files")[0],
    )
    assert len(quoted) == 3
    for quote in quoted:
        quote = " ".join(quote.split())
        assert any(quote in message for message in produced), quote
