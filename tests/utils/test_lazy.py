"""Lazily loaded names: a name loads its module on first use and is kept; an unknown one is an AttributeError."""

from __future__ import annotations

import sys
import types

import pytest

from lemmo.utils.lazy import lazy_names


def _package() -> types.ModuleType:
    module = types.ModuleType("lazy_package")
    module.__getattr__, module.__dir__ = lazy_names(vars(module), {"Fraction": "fractions"})
    return module


def test_a_name_loads_its_module_on_first_use_and_is_kept(monkeypatch):
    monkeypatch.delitem(sys.modules, "fractions", raising=False)
    package = _package()
    assert "Fraction" not in vars(package)
    fraction = package.Fraction
    assert fraction is sys.modules["fractions"].Fraction
    assert vars(package)["Fraction"] is fraction


def test_the_lazy_names_are_listed_before_they_load():
    assert "Fraction" in dir(_package())


def test_an_unknown_name_is_an_attribute_error_naming_the_package_and_the_name():
    with pytest.raises(AttributeError, match="'lazy_package' has no attribute 'Decimal'"):
        _package().Decimal  # noqa: B018
