"""What a run is, shared by the policies that load its models and the training that makes them:
the run config (``run_config``: defaults, schema, loading), the engines and algorithms it may name
(``engines``, ``algorithms``, with the asymmetric actor-critic network ``asymmetric``), the files
of its folder (``run_files``), the env batch it builds (``envs``) and the Ray cluster it joins
(``ray_cluster``). Imports nothing else of ``agents`` but the baselines a run config may name.
"""
