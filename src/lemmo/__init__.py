"""lemmo: learning a task plan for contact-rich manipulation from one multi-modal demonstration (LEMMo-Plan)."""

import os

# lemmo renders only offscreen (the recorder's camera, videos, scene images): MuJoCo's EGL backend, unless the user
# chose another. Set here, before any lemmo module imports mujoco, which reads it once at import.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
