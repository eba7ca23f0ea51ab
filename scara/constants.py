"""The book's numbers that experiments, controllers and sliders share, each written once here.

Nothing here imports anything: every layer of :mod:`scara` may read these.

>>> PAYLOAD, F_D, DT, PATH_DURATION
(4.0, (0.0, 0.0, 40.0), 0.001, 30.0)
"""

__all__ = ["PAYLOAD", "F_D", "DT", "PATH_DURATION"]

PAYLOAD = 4.0
"""The report's payload, unknown to the controllers of the joint-space chapters, kg."""

F_D = (0.0, 0.0, 40.0)
"""The report's desired contact force, ``[f_x, f_y, f_z]``: 40 N up along z into the plane above, N."""

DT = 1e-3
"""The controller's sample period (1 kHz) and the kinematic loops' step, s."""

PATH_DURATION = 30.0
"""Length of the report's trajectory (Tables 1-3; :func:`scara.trajectory.report_trajectory`), s."""
