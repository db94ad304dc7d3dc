"""sloshtray.sim: the MuJoCo UR3e testbed, episodes, recordings, sweeps and the command line.

Everything here runs headless: dm_control is told there is no renderer (its documented
``MUJOCO_GL=disable``) unless the user chose one, so no window or display is ever needed.
"""

import os

os.environ.setdefault("MUJOCO_GL", "disable")
