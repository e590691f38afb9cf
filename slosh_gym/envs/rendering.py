"""Rendering of the environments: ``make_renderer`` gives the renderer of a render mode,
imported only when an env first renders.

- ``rgb_array``: ``raster.RasterRenderer``, a 2-D projection drawn with Pillow (fast enough to
  record videos while training, e.g. with ``gymnasium.wrappers.RecordVideo``);
- ``human``: ``MatplotlibRenderer``, a matplotlib 3D view in a window (it can also return
  frames: ``MatplotlibRenderer("rgb_array", fps)``).

Both draw ``scene.scene``, what is drawn of one spacecraft (see there).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

import numpy as np

from slosh_gym.envs.scene import CIRCLE, EDGES, SceneModel, scene

if TYPE_CHECKING:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from slosh_gym.envs.raster import RasterRenderer

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
def make_renderer(mode: str, fps: float) -> MatplotlibRenderer | RasterRenderer:
    """The renderer of a render mode (``rgb_array`` or ``human``)."""
    if mode == "rgb_array":
        from slosh_gym.envs.raster import RasterRenderer

        return RasterRenderer()
    return MatplotlibRenderer(mode, fps)


class MatplotlibRenderer:
    """Draws the current state of one spacecraft (matplotlib 3D) as an RGB frame or into a window."""

    def __init__(self, mode: str, fps: float, size_px: int = 480) -> None:
        import matplotlib

        self.mode = mode
        self.fps = fps
        dpi = 96
        figsize = (size_px / dpi, size_px / dpi)
        if mode == "human":
            import matplotlib.pyplot as plt
            from matplotlib.backends import BackendFilter, backend_registry

            self._plt = plt
            self.figure = plt.figure(figsize=figsize, dpi=dpi)
            self._window = matplotlib.get_backend().lower() not in backend_registry.list_builtin(
                BackendFilter.NON_INTERACTIVE)
            if self._window:
                plt.show(block=False)
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self.figure = Figure(figsize=figsize, dpi=dpi)
            FigureCanvasAgg(self.figure)
        self.axes = self.figure.add_subplot(projection="3d")
        self.figure.subplots_adjust(left=0.0, right=1.0, bottom=0.08, top=0.92)
        self._title = self.figure.text(0.5, 0.96, "", ha="center", va="center", fontsize=10)
        self._caption = self.figure.text(0.5, 0.05, "", ha="center", va="center", fontsize=8)
        self._legend = self.figure.text(0.5, 0.018, "", ha="center", va="center", fontsize=7, color="0.35")

    def draw(self, model: SceneModel, p: np.ndarray, x: np.ndarray, ep: np.ndarray, obs: np.ndarray,
             out: np.ndarray, time: float) -> np.ndarray | None:
        """Draw the state; returns the (H, W, 3) uint8 frame in ``rgb_array`` mode."""
        drawn = scene(model, p, x, ep, obs, out, time)
        ax = self.axes
        ax.cla()
        ext = drawn["extent"]
        for set_lim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
            set_lim(-ext, ext)
        ax.set_box_aspect((1.0, 1.0, 1.0))
        ax.set_xlabel("n1")
        ax.set_ylabel("n2")
        ax.set_zlabel("n3")
        self._title.set_text(drawn["title"])
        self._caption.set_text(drawn["caption"])
        self._legend.set_text(drawn["legend"])

        box = drawn["hub_box_N"]
        for a, b in EDGES:
            ax.plot(*np.stack([box[a], box[b]]).T, color="0.4", linewidth=0.8)
        for axis, colour in zip(drawn["body_axes_N"], AXIS_COLOURS, strict=True):
            self._arrow(axis * ext, colour, "-")
        for axis, colour in zip(drawn.get("target_axes_N", ()), AXIS_COLOURS, strict=False):
            self._arrow(axis * ext, colour, "--")
        if "thrust_axis_N" in drawn:
            self._arrow(drawn["thrust_axis_N"] * ext, "black", "-")
            self._arrow(drawn["delta_v_direction_N"] * ext, "magenta", "--")

        body = drawn["body_axes_N"]
        for centre, radius, fill in zip(drawn["tanks_N"], drawn["tank_radii"], drawn["tank_fill"], strict=True):
            for i, j in ((0, 1), (1, 2), (2, 0)):
                ring = centre + radius * (np.outer(np.cos(CIRCLE), body[i]) + np.outer(np.sin(CIRCLE), body[j]))
                ax.plot(*ring.T, color="tab:orange", alpha=0.25 + 0.75 * fill, linewidth=0.8)
        for hinge, mass in zip(drawn["hinges_N"], drawn["slosh_N"], strict=True):
            ax.plot(*np.stack([hinge, mass]).T, color="tab:purple", linewidth=1.2)
        if len(drawn["slosh_N"]):
            ax.scatter(*drawn["slosh_N"].T, color="tab:purple", s=25, depthshade=False)

        canvas = self.figure.canvas
        canvas.draw()
        if self.mode == "rgb_array":
            return np.asarray(cast("FigureCanvasAgg", canvas).buffer_rgba())[..., :3].copy()  # __init__'s Agg
        if self._window:
            canvas.flush_events()
            self._plt.pause(1.0 / self.fps)
        return None

    def _arrow(self, tip: np.ndarray, colour: str, style: str) -> None:
        self.axes.plot([0.0, tip[0]], [0.0, tip[1]], [0.0, tip[2]], color=colour, linestyle=style, linewidth=1.5)

    def close(self) -> None:
        if self.mode == "human":
            self._plt.close(self.figure)
