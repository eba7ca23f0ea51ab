"""Controllers of the dynamic chapters, one small module per family.

Each module holds a frozen ``Gains`` dataclass with the book's defaults (the only place they are
written), a compiled control law with the signature :data:`scara.loop_interface.LAW_SIG`, a
``controller(...)`` factory returning a :class:`scara.loop_interface.Controller`, and its design helpers.
The engine that runs them is :func:`scara.sim.simulate`.
"""

from ..loop_interface import LAW_SIG, Controller

__all__ = ["LAW_SIG", "Controller"]
