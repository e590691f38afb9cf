"""An actor-critic policy whose critic sees the privileged observation entries and whose actor does not.

A flight computer has no slosh sensor, but a simulator knows the slosh state. With
``asymmetric_critic: true`` in the run config (and ``env_kwargs: {observe_slosh: true}``, which
adds the privileged ``slosh`` entry to the observation) PPO trains ``AsymmetricActorCriticPolicy``:

- the critic (the value function, used only to train) reads the whole observation;
- the actor reads it through ``ActorInput``, which multiplies every privileged component by zero
  before the first layer, so the action does not depend on them (the first layer's weights of
  those components receive no gradient and stay as initialised).

Actor and critic keep separate feature extractors and MLPs (SB3's ``share_features_extractor=False``).
A deployed actor (``slosh-gym export-onnx``) still takes the full observation vector and ignores
the privileged components: the ONNX graph multiplies by the same mask.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

from slosh_gym.envs.observation import ObservationLayout


def privileged_components(layout: ObservationLayout, history: int = 1) -> list[int]:
    """Indices of the privileged entries' components in an observation of ``layout``, or in
    ``history`` of them concatenated oldest first (``observation_history``, as VecFrameStack)."""
    one = [i for e in layout.entries if e.privileged for i in range(layout.size)[layout.slice(e.name)]]
    return [k * layout.size + i for k in range(history) for i in one]


class ActorInput(BaseFeaturesExtractor):
    """The flattened observation with the ``privileged`` components set to zero (the actor's features)."""

    mask: torch.Tensor  # registered buffer: 0 at the privileged components, 1 elsewhere

    def __init__(self, observation_space: spaces.Box, privileged: Sequence[int]) -> None:
        dim = int(np.prod(observation_space.shape))
        super().__init__(observation_space, dim)
        outside = [int(i) for i in privileged if not 0 <= int(i) < dim]
        if outside:
            raise ValueError(f"privileged: components {outside} lie outside the observation of size {dim}")
        mask = torch.ones(dim)
        mask[[int(i) for i in privileged]] = 0.0
        self.register_buffer("mask", mask)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return torch.flatten(observations, start_dim=1) * self.mask


class AsymmetricActorCriticPolicy(ActorCriticPolicy):
    """SB3's ``ActorCriticPolicy`` (MLP actor and critic, Gaussian actions) whose actor reads the
    observation through ``ActorInput(privileged)`` and whose critic reads all of it.

    ``privileged``: the observation components only the critic sees (``privileged_components``);
    at least one. The other keyword arguments are ``ActorCriticPolicy``'s; the feature extractors
    are never shared."""

    observation_space: spaces.Box

    def __init__(self, observation_space: spaces.Box, action_space: spaces.Space, lr_schedule: Any,
                 privileged: Sequence[int] = (), **kwargs: Any) -> None:
        if len(privileged) == 0:
            raise ValueError("privileged: name at least one observation component that only the critic sees")
        self.privileged = [int(i) for i in privileged]
        super().__init__(observation_space, action_space, lr_schedule,
                         **{**kwargs, "share_features_extractor": False})

    def _build(self, lr_schedule: Any) -> None:
        # called at the end of ActorCriticPolicy.__init__, before the optimiser is made
        self.features_extractor = self.pi_features_extractor = ActorInput(self.observation_space, self.privileged)
        super()._build(lr_schedule)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "privileged": self.privileged}


def actor_mask(sb3_policy: Any) -> np.ndarray | None:
    """The 0/1 mask the actor multiplies its (normalised) input by, or None if it reads it all."""
    extractor = getattr(sb3_policy, "pi_features_extractor", None)
    return extractor.mask.detach().numpy().copy() if isinstance(extractor, ActorInput) else None
