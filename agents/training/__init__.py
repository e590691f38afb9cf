"""Training: the run life cycle and ``train`` (``train``), the engines' trainers (``sb3_engine``,
``rllib_engine``), the periodic evaluation and checkpoints (``callbacks``), residual policies
(``residual``), Ray Tune sweeps (``sweep``, ``sweep_table``) and ``slosh-gym benchmark``
(``benchmark``). The top of ``agents`` below the command line.
"""
