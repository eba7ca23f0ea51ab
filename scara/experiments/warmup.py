"""Compile (or load from numba's cache) every kernel the notebooks use, once, at a notebook's start."""

import numpy as np

__all__ = ["warm_up", "joint_controllers"]


def joint_controllers():
    """The joint-space controllers of the book, with their default gains, as the engine runs them.

    Returns
    -------
    list of scara.loop_interface.Controller
        Computed torque (in joint and in operational space), PD with gravity compensation, robust, and
        adaptive with the base and the full parameter vector.
    """
    from ..control import adaptive, computed_torque, operational_space, pd_gravity, robust

    controllers = [m.controller() for m in (computed_torque, operational_space, pd_gravity, robust)]
    return controllers + [adaptive.controller(parameters=p) for p in ("base", "full")]


def warm_up():
    """Compile or load every kernel the book uses: the model's, the CLIK kernel of every method, the
    simulation engine, every controller law, the contact environment and the potential-field kernels.

    Each kernel runs once on a short reference (a few steps), so that the first interactive run of a
    fresh kernel costs what every later one does. When something had to compile (a cold numba cache:
    about a minute), a line said so when it started (:data:`scara._numba_cache.NOTICE`) and this
    prints how long it took; with a warm cache it prints nothing.

    Returns
    -------
    list of str
        What was warmed: ``["model", "clik", "sim", "force", "potentials"]``.
    """
    from .. import _numba_cache, compiled
    from ..clik import METHODS, run_clik
    from ..robot import Scara

    compiled.warm_up()
    robot = Scara()
    x0 = robot.fkine(np.array([0.3, 1.2, 0.5, 0.0]))
    t = np.arange(3) * 1e-3
    x = np.repeat([[x0[0, 3], x0[1, 3], x0[2, 3], 1.5]], len(t), axis=0)
    z = np.zeros_like(x)
    for method in METHODS:
        run_clik(robot, t, x, z, z, method=method)
    run_clik(robot, t, x, z, method="pseudoinverse", task="xyz", k_0=1.0, k_c=1.0)
    from .. import sim
    from . import potentials
    from .interaction import force_control, impedance_control, parallel_force_position

    sim.warm_up(joint_controllers())
    for loop in ("position", "velocity"):
        force_control(loop=loop, duration=0.002)
    impedance_control(duration=0.002)
    parallel_force_position(duration=0.002)
    potentials.warm_up()
    _numba_cache.end_compile_notice()
    return ["model", "clik", "sim", "force", "potentials"]
