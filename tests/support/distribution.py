"""A package installed for one test: a module and a `.dist-info` whose entry points register what it holds, in a
folder put on sys.path, as `pip install` of a third-party package would leave it."""

from __future__ import annotations

from pathlib import Path


def install_distribution(root: Path, name: str, module_source: str, entry_points: dict[str, dict[str, str]]) -> None:
    """Write the module `name` (`module_source`) and the distribution `name` registering `entry_points` ({group:
    {entry name: 'module:attribute'}}) into `root`; the caller puts `root` on sys.path."""
    (root / f"{name}.py").write_text(module_source)
    info = root / f"{name}-0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0\n")
    groups = (
        f"[{group}]\n" + "".join(f"{entry} = {value}\n" for entry, value in points.items())
        for group, points in entry_points.items()
    )
    (info / "entry_points.txt").write_text("\n".join(groups))
