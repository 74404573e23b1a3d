"""Scene files: the task configuration a demonstration was recorded in, or a new one to plan.

The object types a scene takes come from its task (found through `lemmo.registry`); `random_scene(task, seed)` draws a new one.
"""

from lemmo.scene.io import default_scene_path, load_scene, random_scene, save_scene, scene_from_dict, scene_to_yaml
from lemmo.scene.model import PhysicsSpec, PlacedObject, Scene, SceneObject

__all__ = [
    "PhysicsSpec",
    "PlacedObject",
    "Scene",
    "SceneObject",
    "default_scene_path",
    "load_scene",
    "random_scene",
    "save_scene",
    "scene_from_dict",
    "scene_to_yaml",
]
