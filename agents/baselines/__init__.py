"""The classical baselines: MRP feedback with RCS allocation or wheels (``mrp``), the thrust
baselines with engine feed-forward and input shaping (``thrust``, ``shaping``), the eigenaxis slew
(``slew``), active nutation control (``nutation``); by name and spec: ``registry``. They match the
policy interface (``agents.policies.interface.Policy``) without importing anything of ``agents``
outside this package.
"""
