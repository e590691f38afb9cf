"""Joining Ray: an embedded local instance by default, or an existing cluster by address.

``connect(None)`` starts a local Ray instance in this process (its CPUs: all of this machine's),
never joining a cluster that already runs on this machine;
``connect("auto")`` joins the cluster named by ``RAY_ADDRESS``, else the one started on this
machine by ``ray start --head`` (its address file in Ray's temp dir: ``$RAY_TMPDIR/ray``, else
``$TMPDIR/ray``, else ``/tmp/ray``, as Ray itself looks; a head started with ``--temp-dir`` is
joined by its ``HOST:PORT``);
``connect("HOST:PORT")`` joins the cluster whose head node's GCS listens there. An address that
answers nothing raises ``ValueError`` naming it before Ray is touched (Ray itself would retry
for a minute). Needs the ``ray`` extra (``pip install "slosh-gym[ray]"``).
"""

from __future__ import annotations

import os
import socket
from typing import Any


def address_file() -> str:
    """Where ``ray start --head`` leaves its GCS address (Ray's own convention)."""
    tmp = os.environ.get("RAY_TMPDIR") or os.environ.get("TMPDIR") or "/tmp"
    return os.path.join(tmp, "ray", "ray_current_cluster")


def import_ray() -> Any:
    """The ``ray`` module, or an ImportError saying which extra brings it."""
    try:
        import ray
    except ImportError as e:
        raise ImportError("Ray is not installed: the rllib engine and 'slosh-gym sweep' need the 'ray' extra "
                          "(pip install \"slosh-gym[ray]\")") from e
    return ray


def resolve_address(address: str | None) -> str | None:
    """``HOST:PORT`` of a reachable cluster for ``address`` (None: a local instance, returned as None).

    Raises ValueError naming the address when nothing answers there (or, for ``auto``, when no
    cluster was started on this machine)."""
    if address is None:
        return None
    target = address
    if address == "auto":
        target = os.environ.get("RAY_ADDRESS") or _current_cluster()
        if not target:
            raise ValueError(f"--address auto: no Ray cluster started on this machine (no {address_file()}; "
                             "start one with 'ray start --head', or give its HOST:PORT)")
        if "://" in target:
            raise ValueError(f"--address auto: RAY_ADDRESS={target!r} is a URL (a dashboard or Ray Client "
                             "address); give the head node's GCS address instead, HOST:PORT (port 6379 unless "
                             "'ray start --head --port' said otherwise)")
    host, sep, port = target.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ValueError(f"--address: must be auto or HOST:PORT (got {address!r})")
    try:
        with socket.create_connection((host, int(port)), timeout=3.0):
            pass
    except OSError as e:
        raise ValueError(f"--address {address}: no Ray cluster reachable at {target} ({e.strerror or e})") from None
    return target


def _current_cluster() -> str | None:
    try:
        with open(address_file()) as f:
            return f.read().strip() or None
    except OSError:
        return None


def connect(address: str | None, **local_options: Any) -> Any:
    """Initialise Ray once for this process (see the module docstring); returns the ``ray`` module.

    ``local_options`` (e.g. ``num_cpus``) apply to a local instance only."""
    ray = import_ray()
    target = resolve_address(address)
    if not ray.is_initialized():
        if target is None:
            # "local": a new instance even where a cluster runs on this machine or RAY_ADDRESS is set
            ray.init(address="local", include_dashboard=False, log_to_driver=False, **local_options)
        else:
            ray.init(address=target, log_to_driver=False)
    return ray
