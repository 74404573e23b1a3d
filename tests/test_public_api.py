"""The public surface: `from lemmo import analyze, plan, execute, ...` gives the library calls, each loaded on first
use, so `import lemmo` imports none of the numerical stack, the physics or the LLM client."""

from __future__ import annotations

import importlib
import inspect
import subprocess
import sys

import pytest

import lemmo

HEAVY = ("numpy", "mujoco", "openai", "torch", "scipy", "cv2", "rosbags", "h5py", "pydantic")
README_NAMES = ("analyze", "plan", "execute", "record", "segment", "load", "Scene")


@pytest.mark.parametrize("name", lemmo.__all__)
def test_every_exported_name_resolves(name):
    assert getattr(lemmo, name) is not None


@pytest.mark.parametrize("name", sorted(lemmo._EXPORTS))
def test_an_exported_name_is_the_object_of_the_module_it_names(name):
    assert getattr(lemmo, name) is getattr(importlib.import_module(lemmo._EXPORTS[name]), name)
    assert name in lemmo.__all__


def test_the_names_the_readme_uses_are_exported_and_listed():
    assert set(README_NAMES) <= set(lemmo.__all__)
    assert set(lemmo.__all__) <= set(dir(lemmo))


def test_an_unknown_name_is_an_attribute_error_naming_it():
    with pytest.raises(AttributeError, match="no_such_call"):
        lemmo.no_such_call  # noqa: B018


@pytest.mark.parametrize("name", ["record", "segment", "analyze", "plan", "execute"])
def test_each_library_call_documents_its_arguments_result_and_errors(name):
    doc = inspect.getdoc(getattr(lemmo, name)) or ""
    for section in ("Args:", "Returns:", "Raises:"):
        assert section in doc, f"lemmo.{name}: no {section} section"
    documented = {line.strip().split(":")[0] for line in doc.split("Returns:")[0].splitlines()[1:] if ":" in line}
    for parameter in inspect.signature(getattr(lemmo, name)).parameters:
        assert parameter in documented, f"lemmo.{name}: argument {parameter} is not in Args:"


def test_importing_lemmo_imports_no_heavy_module():
    code = "import sys, lemmo; print('\\n'.join(sys.modules))"
    loaded = set(
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    )
    assert not {m for m in loaded if m.split(".")[0] in HEAVY}
