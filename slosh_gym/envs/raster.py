"""``rgb_array`` frames drawn with a light rasteriser (Pillow's ``ImageDraw``): ~2 ms a frame
(``benchmarks/bench_render.py``), against 75-160 ms for the matplotlib 3D view on the same states.

The same scene as the matplotlib view (``scene.scene``), projected orthographically from
the matplotlib default viewpoint (elevation 30 deg, azimuth -60 deg) so that both views look
alike: the hub box, the body axes b1, b2, b3 (solid red, green, blue), the target axes (dashed,
Pointing) or the thrust axis (solid black) and the delta-V direction (dashed magenta, Burn),
the tanks as three great circles shaded by fill, the slosh masses on their rods, and a small
triad of the inertial axes n1, n2, n3 in the lower left corner for orientation.
"""

from __future__ import annotations

from typing import cast

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from slosh_gym.envs.scene import CIRCLE, EDGES, SceneModel, scene

RGB = tuple[int, int, int]
WHITE: RGB = (255, 255, 255)
GREY: RGB = (102, 102, 102)
LABEL_GREY: RGB = (89, 89, 89)
AXIS_RGB: tuple[RGB, RGB, RGB] = ((214, 39, 40), (44, 160, 44), (31, 119, 180))  # tab:red, tab:green, tab:blue
ORANGE: RGB = (255, 127, 14)
PURPLE: RGB = (148, 103, 189)
BLACK: RGB = (0, 0, 0)
MAGENTA: RGB = (255, 0, 255)
DASH_PX, GAP_PX = 7.0, 5.0


def view_basis(elevation_deg: float = 30.0, azimuth_deg: float = -60.0) -> np.ndarray:
    """Rows: the screen's right and up directions in N components (orthographic view)."""
    el, az = np.radians(elevation_deg), np.radians(azimuth_deg)
    right = np.array([-np.sin(az), np.cos(az), 0.0])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return np.stack([right, up])


def faded(colour: RGB, alpha: float) -> RGB:
    """``colour`` at opacity ``alpha`` over the white background."""
    r, g, b = (round(255 + alpha * (c - 255)) for c in colour)
    return r, g, b


class RasterRenderer:
    """Draws the current state of one spacecraft into an (H, W, 3) uint8 frame."""

    def __init__(self, size_px: int = 480) -> None:
        self.size = size_px
        self.view = view_basis()
        self.centre = np.array([0.5 * size_px, 0.52 * size_px])
        self.half_width = 0.38 * size_px  # screen radius of the scene's extent
        # given a size, load_default loads the FreeType font (Pillow's Aileron Regular)
        self.fonts = {k: cast(ImageFont.FreeTypeFont, ImageFont.load_default(size=round(s * size_px / 480)))
                      for k, s in (("title", 15), ("caption", 12), ("legend", 10))}
        self._backgrounds: dict[str, Image.Image] = {}  # legend -> the frame's fixed parts
        self.title, self.caption = GlyphCache(self.fonts["title"]), GlyphCache(self.fonts["caption"])

    def to_screen(self, points_N: np.ndarray, scale: float) -> np.ndarray:
        """Pixel coordinates (x right, y down) of points in N components about B's origin."""
        xy = np.atleast_2d(points_N) @ (self.view.T * [scale, -scale])
        xy += self.centre
        return xy

    def draw(self, model: SceneModel, p: np.ndarray, x: np.ndarray, ep: np.ndarray, obs: np.ndarray,
             out: np.ndarray, time: float) -> np.ndarray:
        drawn = scene(model, p, x, ep, obs, out, time)
        image = self._background(drawn["legend"]).copy()
        pen = ImageDraw.Draw(image)
        ext = drawn["extent"]
        scale = self.half_width / ext

        def line(points_N: np.ndarray, colour: RGB, width: int, dashed: bool = False) -> None:
            xy = self.to_screen(points_N, scale)
            if dashed:
                for a, b in dashes(xy[0], xy[-1]):
                    pen.line([*a, *b], fill=colour, width=width)
            else:
                pen.line(xy.ravel().tolist(), fill=colour, width=width)

        box = drawn["hub_box_N"]
        for a, b in EDGES:
            line(box[[a, b]], GREY, 1)
        origin = np.zeros(3)
        body = drawn["body_axes_N"]
        for axis, colour in zip(body, AXIS_RGB, strict=True):
            line(np.stack([origin, axis * ext]), colour, 2)
        for axis, colour in zip(drawn.get("target_axes_N", ()), AXIS_RGB, strict=False):
            line(np.stack([origin, axis * ext]), colour, 2, dashed=True)
        if "thrust_axis_N" in drawn:
            line(np.stack([origin, drawn["thrust_axis_N"] * ext]), BLACK, 2)
            line(np.stack([origin, drawn["delta_v_direction_N"] * ext]), MAGENTA, 2, dashed=True)
        for centre, radius, fill in zip(drawn["tanks_N"], drawn["tank_radii"], drawn["tank_fill"], strict=True):
            colour = faded(ORANGE, 0.25 + 0.75 * float(np.clip(fill, 0.0, 1.0)))
            for i, j in ((0, 1), (1, 2), (2, 0)):
                line(centre + radius * (np.outer(np.cos(CIRCLE), body[i]) + np.outer(np.sin(CIRCLE), body[j])),
                     colour, 1)
        r_dot = max(2.0, 0.008 * self.size)
        for hinge, mass in zip(drawn["hinges_N"], drawn["slosh_N"], strict=True):
            line(np.stack([hinge, mass]), PURPLE, 2)
            cx, cy = self.to_screen(mass, scale)[0]
            pen.ellipse([cx - r_dot, cy - r_dot, cx + r_dot, cy + r_dot], fill=PURPLE)

        s = self.size
        self.title.draw(image, (0.5 * s, 0.04 * s), drawn["title"], BLACK)
        self.caption.draw(image, (0.5 * s, 0.95 * s), drawn["caption"], BLACK)
        return np.array(image)

    def _background(self, legend: str) -> Image.Image:
        """The parts that never change (drawn once): the legend and the inertial axes n1, n2, n3
        (grey, labelled) in the lower left corner."""
        if legend not in self._backgrounds:
            s = self.size
            image = Image.new("RGB", (s, s), WHITE)
            pen = ImageDraw.Draw(image)
            pen.text((0.5 * s, 0.982 * s), legend, fill=LABEL_GREY, font=self.fonts["legend"], anchor="mm")
            root = np.array([0.1 * s, 0.84 * s])
            for k, (dx, dy) in enumerate(self.view.T * 0.06 * s):
                tip = root + np.array([dx, -dy])
                pen.line([tuple(root), tuple(tip)], fill=GREY, width=1)
                pen.text(tuple(root + 1.3 * (tip - root)), f"n{k + 1}", fill=LABEL_GREY, font=self.fonts["legend"],
                         anchor="mm")
            self._backgrounds[legend] = image
        return self._backgrounds[legend]

    def close(self) -> None:
        pass


class GlyphCache:
    """Changing text (time, error) drawn from glyphs rendered once per character: a
    FreeType ``draw.text`` costs ~0.8 ms a line, composing cached glyphs a tenth of that."""

    def __init__(self, font: ImageFont.FreeTypeFont) -> None:
        self.font = font
        self.glyphs: dict[str, tuple[np.ndarray, float]] = {}  # char -> (alpha mask, advance [px])
        ascent, descent = font.getmetrics()
        self.height = ascent + descent

    def glyph(self, char: str) -> tuple[np.ndarray, float]:
        if char not in self.glyphs:
            advance = self.font.getlength(char)
            mask = Image.new("L", (int(np.ceil(advance)) + 2, self.height), 0)
            ImageDraw.Draw(mask).text((0, 0), char, fill=255, font=self.font)
            self.glyphs[char] = (np.asarray(mask), advance)
        return self.glyphs[char]

    def draw(self, image: Image.Image, centre: tuple[float, float], text: str, colour: RGB) -> None:
        """``text`` centred on ``centre`` (pixels)."""
        glyphs = [self.glyph(c) for c in text]
        width = sum(advance for _, advance in glyphs)
        line = np.zeros((self.height, int(np.ceil(width)) + 4), dtype=np.uint8)
        x = 0.0
        for mask, advance in glyphs:
            left = round(x)
            target = line[:, left:left + mask.shape[1]]
            np.maximum(target, mask, out=target)
            x += advance
        image.paste(colour, (round(centre[0] - 0.5 * width), round(centre[1] - 0.5 * self.height)),
                    Image.fromarray(line))


def dashes(a: np.ndarray, b: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The dash segments of a dashed line from pixel ``a`` to pixel ``b``."""
    length = float(np.hypot(*(b - a)))
    if length == 0.0:
        return []
    starts = np.arange(0.0, length, DASH_PX + GAP_PX)
    ends = np.minimum(starts + DASH_PX, length)
    u = (b - a) / length
    return [(a + s * u, a + e * u) for s, e in zip(starts, ends, strict=True)]
