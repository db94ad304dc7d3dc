"""sloshtray.identification: liquid FE model, equivalent pendulum model and its identification.

Knows nothing of ``control`` or ``sim`` (DESIGN.md). The package itself imports nothing (import its
modules), so that the command line's ``--help`` stays light.
"""
