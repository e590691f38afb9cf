"""Evaluation: seeded batched rollouts and their metrics (``rollout``, ``manoeuvres``),
``evaluate`` and its files, paired comparisons (``comparison``, ``rigid_reference``), statistics
(``stats``) and figures (``plots``). Runs any policy; trains nothing.
"""
