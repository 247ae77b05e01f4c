"""Sub-commands of ``nao-pointing``: one module each, with ``register(subparsers)``.

A module added here is found by :func:`eval.cli.build_parser` without any
other change. Its ``register`` adds a parser and sets ``func`` to a callable
taking the parsed arguments and returning an exit status.
"""
