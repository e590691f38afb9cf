"""``slosh-gym export-onnx MODEL [-o FILE]``: a trained PPO policy as one ONNX file.

The file maps a batch of raw observations ``obs`` (float32, (n, obs_dim)) to deterministic
actions ``action`` (float32, (n, act_dim)) with everything in between baked in: the
VecNormalize observation normalisation and clipping, the actor MLP, the Gaussian's mean and the
clipping to the action bounds, i.e. what ``agents.policies.PPOPolicy.act`` computes for one
decision. The graph is written node by node from the weights (``onnx.helper``), so no exporter
tracing is involved. ``action_repeat`` (a decision held for that many env steps) is state
across steps and stays with the caller: it is in the file's metadata, with the env id and
kwargs the policy was trained on. So is ``observation_history`` k: a policy trained with k > 1
takes ``obs`` of k * obs_dim, the observations of its last k decisions concatenated oldest
first (zeros for decisions before the episode's first), which the caller keeps. An actor that
ignores privileged components (``asymmetric_critic``, ``agents.asymmetric``) takes the whole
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

from agents.policies import PPOPolicy

OPSET = 17
ACTIVATIONS = {"Tanh": "Tanh", "ReLU": "Relu"}  # torch module -> ONNX operator


def actor_layers(policy: Any) -> list[tuple[str, np.ndarray | None, np.ndarray | None]]:
    """The actor as (operator, weight, bias): Gemm for each Linear, then the activations, ending
    with the action mean (SB3's ``mlp_extractor.policy_net`` then ``action_net``)."""
    import torch
    from stable_baselines3.common.torch_layers import FlattenExtractor

    from agents.asymmetric import ActorInput

    if getattr(policy, "squash_output", False) or not hasattr(policy, "action_net"):
        raise ValueError("model: must be a PPO MlpPolicy with a Gaussian action (no squashing)")
    extractor = getattr(policy, "pi_features_extractor", None)
    if not isinstance(extractor, (FlattenExtractor, ActorInput)):
        raise ValueError(f"model: the actor's features extractor {type(extractor).__name__} has no ONNX export here "
                         f"(supported: FlattenExtractor, agents.asymmetric.ActorInput)")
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


def onnx_graph(policy: PPOPolicy, metadata: dict[str, str]) -> Any:
    """The ONNX model of ``policy``'s deterministic action."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    from agents.asymmetric import actor_mask

    sb3 = policy.model.policy
    obs_dim = int(np.prod(policy.model.observation_space.shape))
    act_dim = int(np.prod(policy.model.action_space.shape))
    init: list[Any] = []

    def const(name: str, value: np.ndarray) -> str:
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
            nodes.append(helper.make_node("Gemm", [x, const(f"W{k}", weight), const(f"b{k}", bias)], [y], transB=1))
        else:
            nodes.append(helper.make_node(op, [x], [y]))
        x = y
    space = policy.model.action_space
    nodes.append(helper.make_node("Clip", [x, const("action_low", space.low.min()),
                                           const("action_high", space.high.max())], ["action"]))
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

    from agents.evaluate import resolve_env
    from slosh_gym import __version__

    policy = PPOPolicy.load(model_spec)
    space = policy.model.action_space
    if not (np.all(space.low == space.low.min()) and np.all(space.high == space.high.max())):
        raise ValueError("model: the action bounds must be the same for every action component")
    env_id, env_kwargs = resolve_env([str(model_spec)])
    metadata = {"env_id": env_id, "env_kwargs": json.dumps(env_kwargs), "action_repeat": str(policy.action_repeat),
                "observation_history": str(policy.observation_history), "source": str(model_spec),
                "slosh_gym_version": __version__}
    name = Path(model_spec).stem if Path(model_spec).suffix == ".zip" else Path(model_spec).name
    path = Path(output) if output is not None else Path(f"{name}.onnx")
    path.parent.mkdir(parents=True, exist_ok=True)
    onnx.save(onnx_graph(policy, metadata), str(path))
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
            seen.append(policy.last_input)
        obs = envs.step(action)[0]
    envs.close()
    return np.concatenate(seen).astype(np.float32)


def max_difference(path: str | Path, policy: PPOPolicy, obs: np.ndarray) -> float:
    """Largest |ONNX action - SB3 deterministic action| over ``obs`` (onnxruntime)."""
    import onnxruntime as ort

    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    onnx_actions = session.run(["action"], {"obs": obs})[0]
    sb3_actions, _ = policy.model.predict(policy.normalize(obs), deterministic=True)
    return float(np.max(np.abs(onnx_actions - sb3_actions)))


def export_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="slosh-gym export-onnx",
        description="Export a trained PPO policy to one ONNX file (observation normalisation and clipping, "
                    "deterministic action, action clipping), then check it with onnxruntime against SB3's "
                    "deterministic actions on the inputs of the policy's own decisions in seeded episodes "
                    "(stacked with the model's observation_history).",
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
    from agents.evaluate import resolve_env

    path = export_onnx(args.model, args.output)
    print(f"wrote {path} ({path.stat().st_size / 1024:.1f} kB)")
    if not args.no_check:
        policy = PPOPolicy.load(args.model)
        env_id, env_kwargs = resolve_env([args.model])
        obs = recorded_observations(policy, env_id, env_kwargs)
        print(f"max |onnx - sb3| over {len(obs)} recorded model inputs of {env_id}: "
              f"{max_difference(path, policy, obs):.2e}")
    return 0
