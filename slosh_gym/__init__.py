"""slosh_gym: Gymnasium environments for spacecraft attitude control with fuel slosh and
depleting propellant.

Importing the package registers the environments and imports nothing heavier than
Gymnasium (the entry points load on ``gym.make``)::

    import gymnasium as gym
    import slosh_gym  # noqa: F401

    env = gym.make("SloshGym/Pointing-v0")
    envs = gym.make_vec("SloshGym/Pointing-v0", num_envs=64)  # the native batched vector env
"""

from gymnasium.envs.registration import register, registry

__version__ = "0.2.0"  # the one source of the version (pyproject reads it)

# id: (single env, native vector env, max_episode_steps), modules under slosh_gym.envs: a task's
# module declares both
ENVIRONMENTS = {
    "SloshGym/Pointing-v0": ("pointing:PointingEnv", "pointing:PointingVectorEnv", 600),
    "SloshGym/Pointing-v1": ("pointing:PointingV1Env", "pointing:PointingV1VectorEnv", 600),
    "SloshGym/Burn-v0": ("burn:BurnEnv", "burn:BurnVectorEnv", 1000),
    "SloshGym/Burn-v1": ("burn:BurnV1Env", "burn:BurnV1VectorEnv", 1000),
    "SloshGym/Burn-v2": ("burn:BurnV2Env", "burn:BurnV2VectorEnv", 1000),
    "SloshGym/ThrustSteering-v0": ("steering:ThrustSteeringEnv", "steering:ThrustSteeringVectorEnv", 1000),
    "SloshGym/ThrustSteering-v1": ("steering:ThrustSteeringV1Env", "steering:ThrustSteeringV1VectorEnv", 1000),
    "SloshGym/PitchProgram-v0": ("pitch_program:PitchProgramEnv", "pitch_program:PitchProgramVectorEnv", 1000),
    "SloshGym/PitchProgram-v1": ("pitch_program:PitchProgramV1Env", "pitch_program:PitchProgramV1VectorEnv", 1000),
    "SloshGym/SpinNutation-v0": ("spin:SpinNutationEnv", "spin:SpinNutationVectorEnv", 30000),
    "SloshGym/SpinNutationBurn-v0": ("spin:SpinNutationBurnEnv", "spin:SpinNutationBurnVectorEnv", 5000),
}


def _register() -> None:
    for env_id, (entry, vector_entry, steps) in ENVIRONMENTS.items():
        if env_id not in registry:  # a re-import must not re-register
            register(id=env_id, entry_point=f"slosh_gym.envs.{entry}",
                     vector_entry_point=f"slosh_gym.envs.{vector_entry}", max_episode_steps=steps)


_register()
