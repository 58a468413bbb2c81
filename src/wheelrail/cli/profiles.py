"""``wheelrail profiles``."""

from __future__ import annotations


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail profiles`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.set_defaults(func=_cmd_profiles)


def _cmd_profiles(args):
    from wheelrail.profiles import builtin_profiles

    for name, desc in builtin_profiles().items():
        print(f"{name:12s} {desc}")
    return 0
