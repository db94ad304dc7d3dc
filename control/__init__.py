"""sloshtray.control: virtual-tray tuning, flatness-based rest-to-rest planning and baselines.

Imports the pendulum model from ``sloshtray.identification``; knows nothing of ``sim``. The package
itself imports nothing (import its modules), so that the command line's ``--help`` stays light.
"""
