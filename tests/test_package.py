"""Importing lemmo: MuJoCo renders offscreen with EGL unless the user chose another backend."""

import os
import subprocess
import sys


def _backend(env: dict[str, str]) -> str:
    code = "import lemmo, mujoco, os; print(os.environ['MUJOCO_GL'])"
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout


def test_without_a_choice_mujoco_renders_with_egl():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    assert _backend(env).strip() == "egl"


def test_the_users_choice_is_kept():
    assert _backend({**os.environ, "MUJOCO_GL": "osmesa"}).strip() == "osmesa"
