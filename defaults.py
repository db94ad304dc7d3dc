"""The one source of defaults: the command line's option declarations and the Python functions use these.

The paper's task (Sect. 5): 0.45 m in 1.6 s, virtual tray m_T = 0.3 kg, pivot L_P = 0.234 m, N' = 2.
One sample rate for every plan: the episode's IK/control rate, so that a plan made from Python and run
in an episode gives the numbers the command line prints (and the README quotes).
"""

from __future__ import annotations

METHOD = "tray"
DISTANCE = 0.45  # [m]
DURATION = 1.6  # [s]
TRAY_MASS = 0.3  # m_T [kg]
PIVOT_HEIGHT = 0.234  # L_P [m]
CONTROL_MODES = 2  # N', modes the controller knows
SAMPLE_RATE = 500.0  # [Hz] plan sampling = the episode's IK/control rate
# The FE check drives the FE model with the plan's motion interpolated linearly between samples:
# it samples the plan finer (at 500 Hz the force NRMSE rises from 3.7e-5 to 4.5e-5).
VALIDATE_SAMPLE_RATE = 1000.0  # [Hz]
PHYSICS_RATE = 1000.0  # [Hz] MuJoCo step rate
MAX_PITCH = 0.35  # [rad] --fastest limit
MAX_ACCELERATION = 5.0  # [m/s^2] --fastest limit
MAX_RESIDUAL = 0.05  # [mm] --fastest limit: the linear check's residual wall elevation
RESIDUAL_PERIODS = 3  # the residual window: this many first-mode periods after the move
WALL_THICKNESS = 0.002  # [m] the simulated glass's wall
MAX_LENGTH = 1e3
"""[m] The largest length or coordinate any input takes (a distance, a task's point, a trajectory's
position, a pivot height): far beyond any arm, and finite in every sum and in a table's mm."""

# The choices the option declarations offer (kept here, light, so that ``--help`` imports no
# numerical stack; the modules that implement them check against the same tuples).
METHODS = ("tray", "tray-robust", "tray-untuned", "upright", "zv", "zvd", "waiter")
MODEL_KINDS = ("axisymmetric", "3d")

# The FE transient (validate):
HHT_ALPHA = -0.05  # slight numerical damping (ρ∞ = 0.905)
# Of the 3rd mode: the tray's FE residual on the Martini glass converges to 0.4 % (halving the step
# changes it by 0.36 %; 128 left it 6.7 % high, 256 1.7 %); 128 a period up to 4x its frequency.
STEPS_PER_PERIOD = 512
