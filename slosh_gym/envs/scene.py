"""What the renderers draw of one spacecraft (``rendering.MatplotlibRenderer``,
``raster.RasterRenderer``): ``scene``, a 3D view in the inertial frame N: the hub as a box with
its body axes b1, b2, b3 (solid red, green, blue), the target frame's axes (dashed, Pointing) or
the thrust axis (solid black) and the commanded delta-V direction (dashed magenta, Burn), each
tank as three great circles shaded by its fill, and each slosh mass on its line from its hinge
(pendulum) or rest point (spring mass).

The scene reads a task model through ``SceneModel``, the part of ``core.TaskModel`` it needs, so
that the renderers do not import the env that makes them.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from slosh_gym.config import SpacecraftConfig
from slosh_gym.dynamics import attitude
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.attitude import mrp_to_dcm
from slosh_gym.dynamics.equations import fed_mass_points
from slosh_gym.envs import guidance, records
from slosh_gym.envs.observation import ObservationLayout


class _Target(Protocol):
    @property
    def target(self) -> int: ...  # records.ATTITUDE or records.THRUST_AXIS


class SceneModel(Protocol):
    """What the scene reads of a task model (``core.TaskModel``): its configuration, not its state."""

    @property
    def env_id(self) -> str: ...
    @property
    def spec(self) -> _Target: ...
    @property
    def spacecraft_config(self) -> SpacecraftConfig: ...
    @property
    def ip(self) -> np.ndarray: ...
    @property
    def observation(self) -> ObservationLayout: ...
    @property
    def constants(self) -> np.ndarray: ...
    @property
    def axis(self) -> np.ndarray: ...


EDGES = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
CIRCLE = np.linspace(0.0, 2.0 * np.pi, 49)


def hub_box(model: SceneModel) -> np.ndarray:
    """The 8 corners (B components) of a box around the hub CoM, tanks and thrusters."""
    sc = model.spacecraft_config
    pts = np.array([sc.hub.r_BcB_B, *(t.r_TB_B for t in sc.tanks), *(t.r_ThB_B for t in sc.thrusters)])
    lo, hi = pts.min(axis=0) - 0.2, pts.max(axis=0) + 0.2
    return np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])


def scene(model: SceneModel, p: np.ndarray, x: np.ndarray, ep: np.ndarray, obs: np.ndarray, out: np.ndarray,
          time: float) -> dict[str, Any]:
    """What is drawn of one spacecraft: geometry in N components about B's origin, captions."""
    sc = model.spacecraft_config
    dcm_nb = np.array(mrp_to_dcm(tuple(x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3]))).reshape(3, 3).T
    points = np.zeros((len(L.fed_table(model.ip)), 2, 3))  # each tank-fed mass: its hinge / rest point, where it is
    fed_mass_points(p, model.ip, x, points)
    hinges, masses = points[:, 0], points[:, 1]
    box = hub_box(model)
    drawn: dict[str, Any] = {
        "title": f"{model.env_id}   t = {time:.1f} s",
        "caption": (f"error {out['attitude_error_deg']:.2f} deg   rate {out['rate_deg_s']:.3f} deg/s   "
                    f"propellant used {out['propellant_used_kg']:.2f} kg"),
        "extent": float(np.linalg.norm(box, axis=1).max()),
        "body_axes_N": dcm_nb.T.copy(),
        "hub_box_N": box @ dcm_nb.T,
        "tanks_N": np.array([t.r_TB_B for t in sc.tanks]).reshape(-1, 3) @ dcm_nb.T,
        "tank_radii": [t.radius for t in sc.tanks],
        "tank_fill": model.observation.read(obs, "fuel").tolist(),
        "hinges_N": hinges @ dcm_nb.T,
        "slosh_N": masses @ dcm_nb.T,
    }
    parts = "orange: tanks   purple: slosh masses"
    if model.spec.target == records.ATTITUDE:
        drawn["legend"] = f"solid red, green, blue: body axes   dashed: target axes   {parts}"
        drawn["target_axes_N"] = np.array([attitude.quat_rotate(tuple(ep["q_RN"]), tuple(e))
                                           for e in np.eye(3)])
    else:
        drawn["legend"] = f"red, green: b1, b2   black: thrust axis   magenta: delta-V   {parts}"
        drawn["thrust_axis_N"] = dcm_nb @ model.axis
        drawn["delta_v_direction_N"] = np.array(guidance.commanded_direction(model.constants[0], ep)[0])
    return drawn
