"""``slosh-gym export-onnx MODEL [-o FILE]``: a trained PPO policy as one ONNX file.

The file maps a batch of raw observations ``obs`` (float32, (n, obs_dim)) to deterministic
actions ``action`` (float32, (n, act_dim)) with everything in between baked in: the
VecNormalize observation normalisation and clipping, the actor MLP, and the policy's deterministic
action for the env it was trained on (metadata ``deterministic_action``): from the Gaussian's mean
and standard deviation the expected command (``agents.policies.expected_command``, for the command floors
in the metadata as ``command_floor``), or the mean clipped to the action bounds, i.e. what
``agents.policies.SB3Policy.act`` computes for one decision of a (non-residual) PPO model. The
graph is written node by node from the weights (``onnx.helper``), so no exporter tracing is
involved. ``action_repeat`` (a decision held for that many env steps) is state
across steps and stays with the caller: it is in the file's metadata, with the env id and
kwargs the policy was trained on. So is ``observation_history`` k: a policy trained with k > 1
takes ``obs`` of k * obs_dim, the observations of its last k decisions concatenated oldest
first (zeros for decisions before the episode's first), which the caller keeps. An actor that
ignores privileged components (``asymmetric_critic``, ``agents.runs.asymmetric``) takes the whole
observation; the graph multiplies those components by zero.

Running it needs only onnxruntime and numpy::

    import onnxruntime as ort
    session = ort.InferenceSession("pointing_ppo.onnx")
    action = session.run(["action"], {"obs": obs[None].astype("float32")})[0][0]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from agents.policies.expected_command import INV_SQRT_2PI, SQRT_HALF, command_floor
from agents.policies.sb3 import PPOPolicy
from agents.runs.envs import make_batch

OPSET = 17
ACTIVATIONS = {"Tanh": "Tanh", "ReLU": "Relu"}  # torch module -> ONNX operator


def actor_layers(policy: Any) -> list[tuple[str, np.ndarray | None, np.ndarray | None]]:
    """The actor as (operator, weight, bias): Gemm for each Linear, then the activations, ending
    with the action mean (SB3's ``mlp_extractor.policy_net`` then ``action_net``)."""
    import torch
    from stable_baselines3.common.torch_layers import FlattenExtractor

    from agents.runs.asymmetric import ActorInput

    if getattr(policy, "squash_output", False) or not hasattr(policy, "action_net"):
        raise ValueError("model: must be a PPO MlpPolicy with a Gaussian action (no squashing)")
    extractor = getattr(policy, "pi_features_extractor", None)
    if not isinstance(extractor, (FlattenExtractor, ActorInput)):
        raise ValueError(f"model: the actor's features extractor {type(extractor).__name__} has no ONNX export here "
                         f"(supported: FlattenExtractor, agents.runs.asymmetric.ActorInput)")
    layers: list[tuple[str, np.ndarray | None, np.ndarray | None]] = []
    for module in [*policy.mlp_extractor.policy_net, policy.action_net]:
        if isinstance(module, torch.nn.Linear):
            layers.append(("Gemm", module.weight.detach().numpy(), module.bias.detach().numpy()))
        elif type(module).__name__ in ACTIVATIONS:
            layers.append((ACTIVATIONS[type(module).__name__], None, None))
        else:
            raise ValueError(f"model: the actor layer {type(module).__name__} has no ONNX export here "
                             f"(supported: Linear, {', '.join(ACTIVATIONS)})")
    return layers


def expected_command_nodes(mean: str, std: np.ndarray, floor: np.ndarray, const: Any) -> list[Any]:
    """Nodes from the Gaussian's ``mean`` to ``action``, the expected command
    ``agents.policies.expected_command.expected_clip(mean, std, floor, 1)``, held inside [floor, 1]."""
    from onnx import helper

    nodes = []

    def psi(z: str) -> str:  # z Phi(z) + phi(z)
        nodes.extend([
            helper.make_node("Mul", [z, const(f"{z}_sqrt_half", SQRT_HALF)], [f"{z}_s"]),
            helper.make_node("Erf", [f"{z}_s"], [f"{z}_erf"]),
            helper.make_node("Add", [f"{z}_erf", const(f"{z}_one", 1.0)], [f"{z}_2cdf"]),
            helper.make_node("Mul", [f"{z}_2cdf", const(f"{z}_half", 0.5)], [f"{z}_cdf"]),
            helper.make_node("Mul", [z, f"{z}_cdf"], [f"{z}_zcdf"]),
            helper.make_node("Mul", [z, z], [f"{z}_sq"]),
            helper.make_node("Mul", [f"{z}_sq", const(f"{z}_minus_half", -0.5)], [f"{z}_arg"]),
            helper.make_node("Exp", [f"{z}_arg"], [f"{z}_exp"]),
            helper.make_node("Mul", [f"{z}_exp", const(f"{z}_norm", INV_SQRT_2PI)], [f"{z}_pdf"]),
            helper.make_node("Add", [f"{z}_zcdf", f"{z}_pdf"], [f"{z}_psi"])])
        return f"{z}_psi"

    nodes += [helper.make_node("Sub", [mean, const("floor", floor)], ["above_floor"]),
              helper.make_node("Div", ["above_floor", const("std", std)], ["z_low"]),
              helper.make_node("Sub", [mean, const("one", 1.0)], ["above_one"]),
              helper.make_node("Div", ["above_one", "std"], ["z_high"])]
    gap = [psi("z_low"), psi("z_high")]
    nodes += [helper.make_node("Sub", gap, ["psi_gap"]),
              helper.make_node("Mul", ["psi_gap", "std"], ["spread"]),
              helper.make_node("Add", ["floor", "spread"], ["expected"]),
              helper.make_node("Max", ["expected", "floor"], ["expected_floored"]),
              helper.make_node("Min", ["expected_floored", "one"], ["action"])]
    return nodes


def onnx_graph(policy: PPOPolicy, metadata: dict[str, str], floor: np.ndarray, mode: str) -> Any:
    """The ONNX model of ``policy``'s deterministic action (``mode``: the expected command for an
    env whose ``command_floor`` is ``floor``, or the clipped mean)."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    from agents.runs.asymmetric import actor_mask

    sb3 = policy.model.policy
    obs_dim = int(np.prod(policy.model.observation_space.shape))
    act_dim = int(np.prod(policy.model.action_space.shape))
    init: list[Any] = []

    def const(name: str, value: np.ndarray | float) -> str:
        init.append(numpy_helper.from_array(np.asarray(value, dtype=np.float32), name))
        return name

    nodes = []
    x = "obs"
    stats = policy.vecnormalize
    if stats is not None and getattr(stats, "norm_obs", False):
        rms = stats.obs_rms
        std = np.sqrt(rms.var + stats.epsilon)
        nodes += [helper.make_node("Sub", [x, const("obs_mean", rms.mean)], ["centred"]),
                  helper.make_node("Div", ["centred", const("obs_std", std)], ["scaled"]),
                  helper.make_node("Clip", ["scaled", const("clip_low", -stats.clip_obs),
                                            const("clip_high", stats.clip_obs)], ["normalized"])]
        x = "normalized"
    mask = actor_mask(sb3)
    if mask is not None:
        nodes.append(helper.make_node("Mul", [x, const("actor_mask", mask)], ["actor_input"]))
        x = "actor_input"
    for k, (op, weight, bias) in enumerate(actor_layers(sb3)):
        y = f"layer{k}"
        if op == "Gemm":
            assert weight is not None and bias is not None, "actor_layers gives every Gemm its weight and bias"
            nodes.append(helper.make_node("Gemm", [x, const(f"W{k}", weight), const(f"b{k}", bias)], [y], transB=1))
        else:
            nodes.append(helper.make_node(op, [x], [y]))
        x = y
    if mode == "expected":
        nodes += expected_command_nodes(x, np.exp(sb3.log_std.detach().numpy()), floor, const)
    else:  # the Gaussian's centre, clipped to the action bounds
        nodes.append(helper.make_node("Clip", [x, const("action_low", -1.0), const("action_high", 1.0)], ["action"]))
    graph = helper.make_graph(
        nodes, "slosh_gym_ppo_policy",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", obs_dim])],
        [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", act_dim])], init)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)],
                              producer_name="slosh_gym", doc_string=__doc__.splitlines()[0])
    model.ir_version = 8  # readable by onnxruntime >= 1.14
    helper.set_model_props(model, metadata)
    onnx.checker.check_model(model)
    return model


def export_onnx(model_spec: str | Path, output: str | Path | None = None) -> Path:
    """Write the ONNX file of a model folder, ``.zip`` or shipped model name; returns its path
    (default ``./<model name>.onnx``)."""
    import onnx

    from agents.policies.factory import resolve_env
    from slosh_gym import __version__

    policy = PPOPolicy.load(model_spec)
    if policy.algorithm.name != "ppo" or policy.residual is not None:
        raise ValueError(f"model: ONNX export takes a non-residual PPO model (this one: algorithm "
                         f"{policy.algorithm.name!r}" + (f", residual on {policy.trained.residual}"
                                                         if policy.residual and policy.trained else "") + ")")
    space = policy.model.action_space
    if not (np.all(space.low == -1.0) and np.all(space.high == 1.0)):
        raise ValueError("model: the action bounds must be [-1, 1] for every action component")
    env_id, env_kwargs = resolve_env([str(model_spec)])
    env = make_batch(env_id, 1, env_kwargs)
    floor, mode = command_floor(env, space.shape[0]), policy.deterministic_mode(env)
    env.close()
    metadata = {"env_id": env_id, "env_kwargs": json.dumps(env_kwargs), "action_repeat": str(policy.action_repeat),
                "observation_history": str(policy.observation_history), "deterministic_action": mode,
                "command_floor": json.dumps(floor.tolist()), "source": str(model_spec),
                "slosh_gym_version": __version__}
    name = Path(model_spec).stem if Path(model_spec).suffix == ".zip" else Path(model_spec).name
    path = Path(output) if output is not None else Path(f"{name}.onnx")
    path.parent.mkdir(parents=True, exist_ok=True)
    onnx.save(onnx_graph(policy, metadata, floor, mode), str(path))
    return path


def recorded_observations(policy: PPOPolicy, env_id: str, env_kwargs: dict[str, Any], num_envs: int = 8,
                          decisions: int = 64, seed: int = 0) -> np.ndarray:
    """The model inputs (``PPOPolicy.last_input``: stacked with ``observation_history``, not
    normalised) of ``policy`` deciding ``decisions`` times in ``num_envs`` seeded episodes, one
    decision every ``action_repeat`` steps."""
    import gymnasium as gym

    import slosh_gym  # noqa: F401  (registers the environments)

    envs = gym.make_vec(env_id, num_envs=num_envs, **env_kwargs)
    obs, _ = envs.reset(seed=seed)
    policy.reset(envs)
    seen = []
    for step in range(decisions * policy.action_repeat):
        action = policy.act(obs, envs)
        if step % policy.action_repeat == 0:
            assert policy.last_input is not None, "act() records the input of the decision it just took"
            seen.append(policy.last_input)
        obs = envs.step(action)[0]
    envs.close()
    return np.concatenate(seen).astype(np.float32)


def max_difference(path: str | Path, policy: PPOPolicy, obs: np.ndarray) -> float:
    """Largest |ONNX action - the policy's deterministic action| over the model inputs ``obs``
    (onnxruntime; the command floor and deterministic action the file was exported for, from its
    metadata)."""
    import onnx
    import onnxruntime as ort

    props = {p.key: p.value for p in onnx.load(str(path)).metadata_props}
    floor = np.array(json.loads(props["command_floor"]), dtype=float)
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    onnx_actions = session.run(["action"], {"obs": obs})[0]
    actions = policy.command(policy.decide(obs), floor, props["deterministic_action"])
    return float(np.max(np.abs(onnx_actions - actions)))


def export_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="slosh-gym export-onnx",
        description="Export a trained PPO policy to one ONNX file (observation normalisation and clipping, "
                    "actor, the expected command of its Gaussian within the action bounds), then check it with "
                    "onnxruntime against the policy's deterministic actions on the inputs of its own decisions in "
                    "seeded episodes (stacked with the model's observation_history).",
        epilog="examples:\n  slosh-gym export-onnx pointing_ppo\n"
               "  slosh-gym export-onnx runs/pointing_ppo/best -o policy.onnx",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("model", metavar="MODEL", help="a shipped model name (pointing_ppo, burn_ppo), a model folder "
                                                  "or a .zip saved by 'train'")
    p.add_argument("-o", "--output", help="ONNX file to write (default ./<model name>.onnx)")
    p.add_argument("--no-check", action="store_true", help="skip the onnxruntime check")
    return p


def main_export(argv: list[str] | None = None) -> int:
    args = export_parser().parse_args(argv)
    from agents.policies.factory import resolve_env

    path = export_onnx(args.model, args.output)
    print(f"wrote {path} ({path.stat().st_size / 1024:.1f} kB)")
    if not args.no_check:
        policy = PPOPolicy.load(args.model)
        env_id, env_kwargs = resolve_env([args.model])
        obs = recorded_observations(policy, env_id, env_kwargs)
        print(f"max |onnx - sb3| over {len(obs)} recorded model inputs of {env_id}: "
              f"{max_difference(path, policy, obs):.2e}")
    return 0
