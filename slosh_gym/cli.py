"""The ``slosh-gym`` command: one entry point, one sub-command per job.

Sub-commands import their machinery lazily, so ``slosh-gym --help`` is instant. Sub-commands
listed in FORWARDED own their argument parsing (``slosh-gym validate --help``).
"""

from __future__ import annotations

import argparse
import importlib
import sys

# sub-command -> (module with main(argv) -> int, one-line help)
FORWARDED = {
    "validate": ("slosh_gym.validation.cli", "cross-check the physics against Basilisk (needs the 'validate' extra)"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="slosh-gym",
        description="Spacecraft attitude control with fuel slosh and depleting propellant: "
        "simulate spacecraft, cross-check the physics against Basilisk, train and evaluate controllers.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from slosh_gym import simulate

    p = sub.add_parser("simulate", help="integrate a spacecraft config; report conservation, plots",
                       description=simulate.__doc__)
    simulate.add_arguments(p)
    p.set_defaults(run=simulate.run)
    for name, (_, text) in FORWARDED.items():
        sub.add_parser(name, help=text, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in FORWARDED:
        return int(importlib.import_module(FORWARDED[argv[0]][0]).main(argv[1:]) or 0)
    args = build_parser().parse_args(argv)
    return int(args.run(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
