"""First lateral slosh mode of a flat-bottom upright cylinder: the pendulum mechanical analogy.

Relations of Dodge (2000), *The New Dynamic Behavior of Liquids in Moving Containers*,
Southwest Research Institute (the update of NASA SP-106), Sec. 3, for a liquid of height h in a
cylinder of radius R (xi = 1.8412, the first root of J1'(xi) = 0)::

    m1 / mL = 2 R tanh(xi h / R) / (xi (xi^2 - 1) h)
    L1      = R / (xi tanh(xi h / R))                          (so a / L1 is the mode's omega^2)
    H1      = h/2 - (R / xi) (tanh(xi h / 2R) - 1 / sinh(xi h / R))   hinge above the liquid CoM

The rest of the liquid, m0 = mL - m1, is rigid; it sits at H0 = -m1 (H1 - L1) / m0 above the
liquid CoM, so that the analogy keeps the liquid's centre of mass. Used to derive the
``kick_stage`` preset (docs/presets.md).

``spinning_ring``: the liquid of a spinning sphere without gravity, thrown against the wall into
a ring outside a coaxial cylindrical free surface; its geometry sets the ``spin_stage`` preset's
pendulum radius (docs/presets.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

XI_11 = 1.8412  # first root of the derivative of the Bessel function J1


@dataclass(frozen=True)
class FirstMode:
    """Pendulum analogy of the first lateral mode; lengths in m, masses in kg."""

    liquid_mass: float  # mL
    slosh_mass: float  # m1
    length: float  # L1, hinge to slosh mass
    hinge_height: float  # H1, hinge above the liquid CoM
    rigid_mass: float  # m0 = mL - m1
    rigid_height: float  # H0, rigid mass above the liquid CoM


def cylinder_first_mode(radius: float, height: float, density: float) -> FirstMode:
    """The first-mode pendulum of a liquid column of ``height`` in a flat-bottom cylinder."""
    for name, value in (("radius", radius), ("height", height), ("density", density)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"cylinder_first_mode: {name} must be a finite number > 0 (got {value!r})")
    k = XI_11 * height / radius
    liquid = math.pi * radius * radius * height * density
    slosh = liquid * 2.0 * radius * math.tanh(k) / (XI_11 * (XI_11 * XI_11 - 1.0) * height)
    length = radius / (XI_11 * math.tanh(k))
    hinge = 0.5 * height - radius / XI_11 * (math.tanh(0.5 * k) - 1.0 / math.sinh(k))
    rigid = liquid - slosh
    return FirstMode(liquid, slosh, length, hinge, rigid, -slosh * (hinge - length) / rigid)


@dataclass(frozen=True)
class SpinningRing:
    """Liquid of a spinning sphere of radius R at a fill fraction f, held by the centrifugal field
    against the wall: the sphere outside a coaxial cylinder of radius a (the free surface)."""

    # a = R sqrt(1 - f^(2/3)), from the ring's volume (4 pi / 3) (R^2 - a^2)^(3/2) = f (4 pi / 3) R^3
    free_surface_radius: float
    radius_of_gyration: float  # about the spin axis: k^2 = R^2 - (3/5) (R^2 - a^2)


def spinning_ring(radius: float, fill: float) -> SpinningRing:
    """The ring's free surface and its radius of gyration about the spin axis (integrals over the
    ring of height 2 sqrt(R^2 - r^2) at the axial distance r, a <= r <= R)."""
    if not (math.isfinite(radius) and radius > 0.0):
        raise ValueError(f"spinning_ring: radius must be a finite number > 0 (got {radius!r})")
    if not (math.isfinite(fill) and 0.0 < fill <= 1.0):
        raise ValueError(f"spinning_ring: fill must lie in (0, 1] (got {fill!r})")
    s = fill ** (2.0 / 3.0) * radius * radius  # R^2 - a^2
    return SpinningRing(math.sqrt(radius * radius - s), math.sqrt(radius * radius - 0.6 * s))
