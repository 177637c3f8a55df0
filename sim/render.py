"""Offscreen images and videos of the kitchen, headless.

Rendering goes through :class:`mujoco.Renderer` on the EGL backend (set by importing
``sim``; Mesa's llvmpipe renders in software here). Shadows and reflections are off:
they cost several times the frame time on a software renderer and add nothing to a
picture meant to show where things are. Videos are MP4 through imageio's ffmpeg plugin
(the ``imageio-ffmpeg`` wheel bundles the encoder); where it is missing, the frames are
written as a numbered PNG series instead. A small looping GIF of the same frames (fewer
of them, scaled down, written by Pillow, imageio's own dependency) is what a README can
show inline.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np
import numpy.typing as npt

from sim.errors import RenderError, UnknownSimEntity
from sim.world import KitchenWorld

__all__ = ["SceneRenderer", "VideoRecorder", "mp4_available", "render_views", "write_gif"]

logger = logging.getLogger(__name__)

Image = npt.NDArray[np.uint8]


def mp4_available() -> bool:
    """Whether an MP4 encoder (imageio-ffmpeg) is installed."""
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True


class SceneRenderer:
    """Renders cameras of a world into RGB arrays."""

    def __init__(self, world: KitchenWorld, width: int = 640, height: int = 480) -> None:
        self.world = world
        try:
            self._renderer = mujoco.Renderer(world.model, height=height, width=width)
        except Exception as exc:  # MuJoCo raises plain exceptions for a missing GL context
            raise RenderError(
                f"offscreen rendering failed ({exc}); set MUJOCO_GL=egl (Mesa's libEGL) or MUJOCO_GL=osmesa "
                "(Debian package libosmesa6) before Python starts"
            ) from exc
        self._option = mujoco.MjvOption()
        self._option.geomgroup[:] = [1, 1, 1, 0, 0, 0]
        self._option.sitegroup[:] = 0

    def cameras(self) -> list[str]:
        """Names of the cameras in the model."""
        m = self.world.model
        return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_CAMERA, i) or "" for i in range(m.ncam)]

    def render(self, camera: str = "scene") -> Image:
        """One RGB image (height x width x 3, uint8) from ``camera``."""
        if camera not in self.cameras():
            raise UnknownSimEntity(camera, "camera", self.cameras())
        self._renderer.update_scene(self.world.data, camera=camera, scene_option=self._option)
        scene = self._renderer.scene
        scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return np.asarray(self._renderer.render(), dtype=np.uint8).copy()

    def save_png(self, path: Path, camera: str = "scene") -> Path:
        """Render ``camera`` into a PNG file."""
        path.parent.mkdir(parents=True, exist_ok=True)
        iio.imwrite(path, self.render(camera))
        return path

    def close(self) -> None:
        """Free the GL context."""
        self._renderer.close()


class VideoRecorder:
    """Captures frames from a camera on a world ticker while the simulation runs."""

    def __init__(
        self,
        world: KitchenWorld,
        camera: str = "scene",
        fps: float = 10.0,
        width: int = 480,
        height: int = 360,
    ) -> None:
        self.renderer = SceneRenderer(world, width, height)
        self.camera = camera
        self.fps = fps
        self.frames: list[Image] = []
        self._remove = world.add_ticker(
            lambda _w: self.frames.append(self.renderer.render(camera)), 1.0 / fps, "video"
        )

    def stop(self) -> None:
        """Stop capturing."""
        self._remove()

    def save(self, path: Path) -> list[Path]:
        """Write an MP4 at ``path`` (without an encoder: PNGs ``<stem>_0000.png``...); returns the files."""
        self.stop()
        if not self.frames:
            raise RenderError("no frames were captured; step the world while the recorder runs")
        path.parent.mkdir(parents=True, exist_ok=True)
        if mp4_available() and path.suffix.lower() == ".mp4":
            _write_ffmpeg(path, self.frames, self.fps)
            return [path]
        out = []
        for i, frame in enumerate(self.frames):
            p = path.with_name(f"{path.stem}_{i:04d}.png")
            iio.imwrite(p, frame)
            out.append(p)
        return out

    def save_gif(self, path: Path, *, width: int = 480, max_frames: int = 80) -> Path:
        """Write the frames as a small looping GIF at ``path`` (see :func:`write_gif`)."""
        self.stop()
        if not self.frames:
            raise RenderError("no frames were captured; step the world while the recorder runs")
        return write_gif(path, self.frames, self.fps, width=width, max_frames=max_frames)


def write_gif(
    path: Path, frames: Sequence[Image], fps: float, *, width: int = 480, max_frames: int = 80
) -> Path:
    """Write a looping GIF of ``frames`` (shot at ``fps``) at ``path``, small enough to show inline.

    At most ``max_frames`` frames are kept, evenly spaced over the whole run, each shown as
    long as the stretch of simulated time it stands for, and scaled to ``width`` pixels
    wide (never up). All frames share one palette, taken from a few of them, without
    dithering: a rendered scene has few colours, and dither noise that changes from frame
    to frame is what makes a GIF large (about five times here).
    """
    from PIL import Image as PILImage  # imageio's own GIF plugin depends on Pillow

    if not frames:
        raise RenderError("no frames to write into a GIF")
    if width < 16 or max_frames < 1 or fps <= 0:
        raise RenderError(
            f"GIF width must be >= 16, max_frames >= 1, fps > 0; got {width}, {max_frames}, {fps}"
        )
    step = max(1, math.ceil(len(frames) / max_frames))
    kept = [PILImage.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames[::step]]
    w, h = kept[0].size
    size = (min(width, w), max(1, round(h * min(width, w) / w)))
    if size != (w, h):
        kept = [f.resize(size, PILImage.Resampling.LANCZOS) for f in kept]
    sample = kept[:: max(1, len(kept) // 8)]
    mosaic = PILImage.fromarray(np.concatenate([np.asarray(f) for f in sample], axis=0))
    palette = mosaic.quantize(colors=255, method=PILImage.Quantize.MEDIANCUT)
    indexed = [f.quantize(palette=palette, dither=PILImage.Dither.NONE) for f in kept]
    path.parent.mkdir(parents=True, exist_ok=True)
    indexed[0].save(
        path,
        format="GIF",
        save_all=True,
        append_images=indexed[1:],
        duration=round(1000.0 * step / fps),
        loop=0,
        optimize=True,
    )
    return path


def _write_ffmpeg(path: Path, frames: list[Image], fps: float) -> None:
    import imageio.v2 as iio2

    writer = iio2.get_writer(str(path), fps=fps, codec="libx264", quality=7, macro_block_size=8)
    try:
        for frame in frames:
            writer.append_data(frame)
    finally:
        writer.close()


def render_views(world: KitchenWorld, out_dir: Path, width: int = 960, height: int = 720) -> list[Path]:
    """Write ``scene.png`` (the overview camera) and ``head_camera.png`` (what the robot sees)."""
    renderer = SceneRenderer(world, width, height)
    try:
        return [
            renderer.save_png(out_dir / "scene.png", "scene"),
            renderer.save_png(out_dir / "head_camera.png", "head_camera"),
        ]
    finally:
        renderer.close()
