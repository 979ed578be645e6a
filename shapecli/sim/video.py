"""A video of one simulated grasp: MuJoCo's offscreen renderer
draws the fingers, the palm and the object every few steps while the grasp closes,
settles and goes through its tests, each frame labelled with the test; written as an
animated GIF (no video codec needed).

The renderer needs an OpenGL context without a window: EGL (or OSMesa), chosen with
``MUJOCO_GL`` before MuJoCo is imported (:func:`use_offscreen_gl`). Where neither works,
:class:`RenderError` says why.
"""

from __future__ import annotations

import io
import os

import numpy as np

from shapecli.design.file import DesignFile, as_design_file
from shapecli.errors import RenderError
from shapecli.sim.world import SimSettings, metres_per_unit

__all__ = ["Recorder", "grasp_video", "use_offscreen_gl"]

FPS = 20  # frames per simulated second (the video plays in real time)
SIZE = (480, 360)  # width, height (px)


def use_offscreen_gl() -> None:
    """Ask MuJoCo for a windowless OpenGL context (EGL, else OSMesa, whichever library
    this machine has) unless the environment chose one; effective only before ``mujoco``
    is first imported. With neither, MuJoCo keeps its default and the renderer's error
    says what is missing."""
    import ctypes.util

    if "MUJOCO_GL" in os.environ:
        return
    for platform, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(library):
            os.environ["MUJOCO_GL"] = platform
            return


class Recorder:
    """Called after every simulation step (``watch``); keeps a frame every
    1/``FPS`` s of simulated time, labelled with the current ``phase``."""

    def __init__(self, view: dict, settings: SimSettings):
        self.view, self.every = view, max(1, round(1.0 / (FPS * settings.timestep)))
        self.frames: list = []
        self.phase = ""
        self._renderer = self._camera = None
        self._steps = 0

    def __call__(self, model, data) -> None:
        self._steps += 1
        if self._steps % self.every:
            return
        first = self._renderer is None
        if first:
            self._start(model)
        try:
            self._renderer.update_scene(data, camera=self._camera)
            self.frames.append((self._renderer.render().copy(), self.phase))
        except Exception as e:  # noqa: BLE001 -- a context that starts but cannot draw
            if not first:
                raise
            raise RenderError(_why(e)) from None

    def _start(self, model) -> None:
        import mujoco

        model.vis.global_.offwidth, model.vis.global_.offheight = SIZE
        try:
            self._renderer = mujoco.Renderer(model, SIZE[1], SIZE[0])
        except Exception as e:  # noqa: BLE001 -- MuJoCo's and PyOpenGL's errors alike
            raise RenderError(_why(e)) from None
        camera = mujoco.MjvCamera()
        camera.lookat[:] = self.view["lookat"]
        camera.distance = self.view["distance"]
        camera.azimuth, camera.elevation = self.view["azimuth"], self.view["elevation"]
        self._camera = camera

    def gif(self, title: str) -> bytes:
        """The frames as an animated GIF, each with the title and its phase written on."""
        from PIL import Image, ImageDraw

        if not self.frames:
            raise RenderError("--video: the simulation ended before its first frame")
        images = []
        for pixels, phase in self.frames:
            image = Image.fromarray(pixels)
            draw = ImageDraw.Draw(image)
            draw.text((8, 6), title, fill=(255, 255, 255))
            draw.text((8, 20), phase, fill=(255, 255, 120))
            images.append(image.quantize(colors=128, method=Image.Quantize.MEDIANCUT))
        out = io.BytesIO()
        images[0].save(
            out,
            format="GIF",
            save_all=True,
            append_images=images[1:],
            duration=round(1000 / FPS),
            loop=0,
        )
        return out.getvalue()


def _why(error: Exception) -> str:
    first = (str(error).splitlines() or [type(error).__name__])[0]
    return (
        f"--video: MuJoCo's offscreen renderer cannot start here (MUJOCO_GL="
        f"{os.environ.get('MUJOCO_GL', '')}: {first}); it needs EGL (libegl1) or OSMesa "
        "(libosmesa6, MUJOCO_GL=osmesa)"
    )


def grasp_video(
    design: DesignFile | dict, simulate, model, item: dict, settings: SimSettings
) -> bytes:
    """One item of :func:`shapecli.sim.simulation_plan` simulated again, recorded: a GIF
    seen from above the plane (a gripper) or from beside the palm (the hand)."""

    design = as_design_file(design)
    s = metres_per_unit(design.units)
    centre = np.zeros(3)
    centre[: len(item["center"])] = np.asarray(item["center"], dtype=float) * s
    r = float(item["radius"]) * s
    if design.is_hand:
        reach = design.hand.palm_radius * s
        view = {"lookat": centre, "distance": 4.0 * reach, "azimuth": 150.0, "elevation": -25.0}
    else:
        view = {"lookat": centre, "distance": 10.0 * r, "azimuth": 90.0, "elevation": -90.0}
    recorder = Recorder(view, settings)
    simulate(model, item, settings, recorder)
    # an outline's or a mesh's size
    size = "size" if item.get("vertices") is not None or item.get("mesh") else "r"
    return recorder.gif(f"{design.name}: {item['target']}, {size} = {item['radius']:.4g}")
