"""lemmo: learning a task plan for contact-rich manipulation from one multi-modal demonstration (LEMMo-Plan).

The library calls, importable from here::

    from lemmo import analyze, execute, load_scene, plan, record

    record("cable", "demo.h5")                     # a simulated demonstration
    demo_plan = analyze("demo.h5")                 # its task plan: skills, domain, success conditions
    new_plan = plan(demo_plan, "new_scene.yaml")   # a validated plan for a new scene
    result = execute(new_plan, "new_scene.yaml")   # on the simulator (or robot="remote:HOST:PORT")

Each name loads its module on first use (PEP 562), so `import lemmo` (and `lemmo --help`) imports none of the
numerical stack.
"""

import os
from typing import TYPE_CHECKING

from lemmo.utils.lazy import lazy_names

# lemmo renders only offscreen (the recorder's camera, videos, scene images): MuJoCo's EGL backend, unless the user
# chose another. Set here, before any lemmo module imports mujoco, which reads it once at import.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"

if TYPE_CHECKING:
    from lemmo.demonstration import Demonstration, load
    from lemmo.pipeline import Execution, PipelineConfig, analyze, execute, plan, record, run_pipeline, segment
    from lemmo.planning import ExecutionLog, Plan, load_plan
    from lemmo.reasoning.demo_plan import DemoTaskPlan, load_demo_plan
    from lemmo.scene import Scene, load_scene, random_scene
    from lemmo.tactile.segment import Segmentation

_EXPORTS = {
    "record": "lemmo.pipeline",
    "segment": "lemmo.pipeline",
    "analyze": "lemmo.pipeline",
    "plan": "lemmo.pipeline",
    "execute": "lemmo.pipeline",
    "run_pipeline": "lemmo.pipeline",
    "PipelineConfig": "lemmo.pipeline",
    "Execution": "lemmo.pipeline",
    "load": "lemmo.demonstration",
    "Demonstration": "lemmo.demonstration",
    "Scene": "lemmo.scene",
    "load_scene": "lemmo.scene",
    "random_scene": "lemmo.scene",
    "Segmentation": "lemmo.tactile.segment",
    "DemoTaskPlan": "lemmo.reasoning.demo_plan",
    "load_demo_plan": "lemmo.reasoning.demo_plan",
    "Plan": "lemmo.planning",
    "load_plan": "lemmo.planning",
    "ExecutionLog": "lemmo.planning",
}
"""Each public name and the module that defines it."""

__all__ = [
    "Demonstration",
    "DemoTaskPlan",
    "Execution",
    "ExecutionLog",
    "PipelineConfig",
    "Plan",
    "Scene",
    "Segmentation",
    "__version__",
    "analyze",
    "execute",
    "load",
    "load_demo_plan",
    "load_plan",
    "load_scene",
    "plan",
    "random_scene",
    "record",
    "run_pipeline",
    "segment",
]


__getattr__, __dir__ = lazy_names(globals(), _EXPORTS)
