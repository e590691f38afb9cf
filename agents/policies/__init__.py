"""Policies: the interface (``interface.Policy``), the trained models' policies (``sb3``,
``rllib``), the reference policies (``reference``: random, zero), deterministic actions without
clipping bias (``expected_command``), ONNX export (``onnx_export``) and the factory
(``factory.load_policy``: a policy from a spec string).

The names below are re-exported here because the shipped models' READMEs and the package's
docstring name them by these paths (``agents.policies.PPOPolicy.load("burn_ppo")``).
"""

from agents.policies.factory import load_policy
from agents.policies.interface import Policy
from agents.policies.sb3 import PPOPolicy, SB3Policy

__all__ = ["PPOPolicy", "Policy", "SB3Policy", "load_policy"]
