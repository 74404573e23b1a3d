"""Scene files: the task configuration a demonstration was recorded in, or a new one to plan."""

from lemmo.scene.io import default_scene_path, load_scene, save_scene, scene_from_dict, scene_to_yaml
from lemmo.scene.model import BottleObject, CableObject, CapObject, ClipObject, PhysicsSpec, Scene
from lemmo.scene.random import random_cable_scene, random_cap_scene

__all__ = [
    "BottleObject",
    "CableObject",
    "CapObject",
    "ClipObject",
    "PhysicsSpec",
    "Scene",
    "default_scene_path",
    "load_scene",
    "random_cable_scene",
    "random_cap_scene",
    "save_scene",
    "scene_from_dict",
    "scene_to_yaml",
]
