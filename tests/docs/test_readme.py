"""The README is the front door: short, the five steps, the two commands, and the results table of the run it
names, whose numbers must be that run's results files'."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from lemmo.eval.report import GROUP_NAMES as GROUP_ROWS

ROOT = Path(__file__).parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _results_files() -> dict[str, dict]:
    """The results files of the run folders the README names, by task."""
    folders = sorted(set(re.findall(r"`(docs/results/[\w.-]+)/`", README)))
    assert folders, "the README names no run folder under docs/results/"
    files = {}
    for folder in folders:
        for path in sorted((ROOT / folder).glob("*.json")):
            data = json.loads(path.read_text())
            files[data["task"]] = data
    return files


def _table_rows() -> dict[str, list[str]]:
    """The README's results table: each group row's cells after the description, by row label."""
    rows = {}
    for line in README.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] in GROUP_ROWS.values():
            rows[cells[0]] = cells[2:]
    return rows


def _header() -> list[str]:
    line = next(ln for ln in README.splitlines() if ln.startswith("| group |"))
    return [c.strip() for c in line.strip().strip("|").split("|")][2:]


def test_the_readme_is_at_most_150_lines():
    assert len(README.splitlines()) <= 150


def test_the_readme_names_the_five_steps_in_order():
    assert "## What lemmo does, in five steps" in README
    steps = re.findall(r"^(\d)\. \*\*(\w+)", README, flags=re.MULTILINE)
    assert steps == [("1", "Record"), ("2", "Segment"), ("3", "Reason"), ("4", "Plan"), ("5", "Execute")]


def test_the_two_commands_are_the_makefiles_targets():
    assert "make demo" in README and "make test" in README
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^demo:", makefile, flags=re.MULTILINE) and re.search(r"^test:", makefile, flags=re.MULTILINE)


def test_the_results_table_is_the_named_runs_success():
    files, rows = _results_files(), _table_rows()
    assert set(rows) == set(GROUP_ROWS.values())
    tasks = _header()
    assert set(tasks) == set(files), f"table columns {tasks}, results files {sorted(files)}"
    for column, task in enumerate(tasks):
        for group, label in GROUP_ROWS.items():
            cell = rows[label][column]
            assert cell.split(" ")[0] == f"{files[task]['groups'][group]['success']:.2f}", (task, group, cell)


def test_the_provenance_line_names_the_runs_commit_and_seed():
    files = _results_files()
    for data in files.values():
        assert f"commit {data['commit'][:7]}" in README and f"Seed {data['seed']}" in README
    assert "scripts/reported_run.sh" in README and (ROOT / "scripts" / "reported_run.sh").is_file()


def test_every_local_link_and_image_of_the_readme_exists():
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README)
    local = [t for t in targets if not t.startswith(("http://", "https://"))]
    assert "docs/images/pipeline.png" in local
    assert [t for t in local if not (ROOT / t).exists()] == []


def test_the_results_page_holds_the_named_runs_sections():
    page = (ROOT / "docs" / "results.md").read_text(encoding="utf-8")
    for folder in sorted(set(re.findall(r"`(docs/results/[\w.-]+)/`", README))):
        assert (ROOT / folder / "section.md").read_text(encoding="utf-8").strip() in page, folder


def _library_example() -> str:
    """The README's library example (its one ```python block)."""
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert len(blocks) == 1, f"the README has {len(blocks)} python examples, expected the one library example"
    return blocks[0]


def test_the_library_example_calls_the_public_surface_as_it_is_declared():
    """Every name the example imports is exported by `lemmo`, and every call to one binds to its signature."""
    import ast
    import inspect

    import lemmo

    tree = ast.parse(_library_example())
    imported = {
        a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module == "lemmo" for a in n.names
    }
    assert imported and imported <= set(lemmo.__all__), sorted(imported - set(lemmo.__all__))
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) in imported]
    assert imported <= {c.func.id for c in calls}, "the example imports a name it does not use"
    for call in calls:
        signature = inspect.signature(getattr(lemmo, call.func.id))
        args = [None] * len(call.args)
        kwargs = {k.arg: None for k in call.keywords}
        signature.bind(*args, **kwargs)  # raises TypeError where the example calls it wrongly


@pytest.mark.slow
def test_the_library_example_runs(tmp_path, monkeypatch):
    """The example as a newcomer pastes it: it records, learns, plans and executes (about a minute)."""
    monkeypatch.chdir(tmp_path)
    exec(compile(_library_example(), "README.md", "exec"), {})  # noqa: S102 - the README's own example
    assert (tmp_path / "demo.h5").is_file()
