"""The simulated kitchen: MuJoCo world, mobile dual-arm robot, perception, human, faults, rendering.

Importing ``sim`` selects MuJoCo's headless EGL rendering backend unless ``MUJOCO_GL`` is
already set, because MuJoCo picks its OpenGL backend once, when it is first imported, and
these machines have no display; ``MUJOCO_GL=osmesa`` (Debian ``libosmesa6``) works too.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

__all__: list[str] = []
