"""The ROS bag package: its names load on first use (importing it, or the demonstration format, imports no
`rosbags`), and its deprecated path still gives the same names with a warning naming the new one."""

from __future__ import annotations

import importlib
import subprocess
import sys
import warnings

import pytest

import lemmo.interop.rosbag as rosbag


def _modules_after(statement: str) -> set[str]:
    code = f"import sys\n{statement}\nprint('\\n'.join(sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(out.split())


@pytest.mark.parametrize("name", rosbag.__all__)
def test_every_public_name_resolves_to_the_module_that_defines_it(name):
    value = getattr(rosbag, name)
    home = importlib.import_module(rosbag._HOMES[name])
    assert getattr(home, name) is value


def test_an_unknown_name_is_an_attribute_error_naming_it():
    with pytest.raises(AttributeError, match="no_such_name"):
        rosbag.no_such_name  # noqa: B018


@pytest.mark.parametrize("statement", ["import lemmo.interop.rosbag", "import lemmo.demonstration"])
def test_importing_the_package_or_the_format_imports_no_rosbags(statement):
    loaded = _modules_after(statement)
    assert not {m for m in loaded if m == "rosbags" or m.startswith("rosbags.")}


def test_the_deprecated_path_warns_naming_the_new_one_and_gives_the_same_names():
    sys.modules.pop("lemmo.demonstration.rosbag", None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        old = importlib.import_module("lemmo.demonstration.rosbag")
    assert any(issubclass(w.category, DeprecationWarning) and "lemmo.interop.rosbag" in str(w.message) for w in caught)
    assert sorted(dir(old)) == sorted(rosbag.__all__)
    assert all(getattr(old, name) is getattr(rosbag, name) for name in rosbag.__all__)
    with pytest.raises(AttributeError, match="lemmo.interop.rosbag"):
        old.no_such_name  # noqa: B018
