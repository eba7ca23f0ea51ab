"""Physical parameters of the SCARA, in the report's notation.

The report fixes the geometry (Table 4: ``a1 = a2 = 0.5`` m) but gives no masses or inertias; the
defaults below are plausible values for a SCARA of 1 m reach with harmonic-drive joints 1, 2, 4 and a
ball-screw joint 3. They live here and nowhere else.
"""

import math
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from ._generated import PARAMETER_NAMES
from .errors import ScaraValueError
from .validate import real_array, real_scalar

__all__ = ["ScaraParameters", "inertia_extremes"]


LENGTH_MAX = 100.0
"""Largest link length or centre-of-mass distance accepted, m."""
LENGTH_MIN = 1e-3
"""Smallest link length ``a1``, ``a2`` accepted, m."""
G0_MAX = 1000.0
"""Largest gravitational acceleration accepted, m/s^2."""
MASS_MAX = 1e6
"""Largest mass accepted, kg."""
INERTIA_MAX = 1e6
"""Largest moment of inertia accepted, kg m^2."""
GEAR_MAX = 1e6
"""Largest gear ratio magnitude accepted (rad/rad, rad/m)."""
CONDITION_MAX = 1e12
"""Largest condition number of B(q) accepted (SI units): beyond it B counts as singular."""

_FOURS = {"m_l": MASS_MAX, "I_l": INERTIA_MAX, "m_m": MASS_MAX, "I_m": INERTIA_MAX}


def inertia_extremes(P):
    """``B`` at ``cos(theta2) = 1`` and ``-1``: the two matrices that decide definiteness, (2, 4, 4).

    ``B(q)`` depends on ``q`` only through ``c = cos(theta2)``, affinely: ``B = B_0 + c B_1``.

    Parameters
    ----------
    P : sequence of float
        The parameter vector of the generated code
        (:meth:`ScaraParameters.as_array() <scara.ScaraParameters.as_array>`).

    Returns
    -------
    (2, 4, 4) ndarray
        ``B`` at ``cos(theta2) = 1`` and at ``cos(theta2) = -1``.
    """
    from . import _generated as _g

    out = np.empty((2, 4, 4))
    for k, theta2 in enumerate((0.0, math.pi)):
        _g.inertia([0.0, theta2, 0.0, 0.0], list(P), out[k])
        out[k, 1, 0] = out[k, 0, 1]  # exact symmetry (the generated code already writes it so)
    return out


def _check_definite(params):
    B = inertia_extremes(params.as_array())
    lam = np.linalg.eigvalsh(B)  # ascending, per matrix
    lo, hi = float(lam[:, 0].min()), float(lam[:, -1].max())
    if not lo > hi / CONDITION_MAX:
        which = "theta2 = 0" if lam[0, 0] <= lam[1, 0] else "theta2 = pi"
        raise ScaraValueError(
            f"these masses and inertias make the inertia matrix B(q) singular or not positive definite: at "
            f"{which} its smallest eigenvalue is {lo:.6g} against a largest of {hi:.6g} (condition above "
            f"{CONDITION_MAX:g}); give the links, motors or rotors mass and inertia "
            f"(m_l={params.m_l!r}, I_l={params.I_l!r}, m_m={params.m_m!r}, I_m={params.I_m!r}, k_r={params.k_r!r})"
        )


@dataclass(frozen=True)
class ScaraParameters:
    """Geometry, masses, inertias and gear ratios of the SCARA (SI units).

    Parameters
    ----------
    a1, a2 : float
        Link lengths (DH ``a_i``), m. Report Table 4: 0.5 and 0.5.
    l1, l2 : float
        Distance of the centre of mass of link 1 (2) from joint 1 (2), along the link, m.
    l3, l4 : float
        Depth of the centre of mass of link 3 (the quill) and link 4 (the wrist) below the origin of
        frame 3 (4), m. They do not change the equations of motion (only the report's ``pi`` holds
        ``m_l3 l3`` and ``m_l4 l4``, which are not identifiable).
    g0 : float
        Gravitational acceleration, m/s^2, acting along ``-z0``.
    m_l : 4-tuple of float
        Link masses, kg.
    I_l : 4-tuple of float
        Link moments of inertia about the vertical axis through the link's centre of mass, kg m^2.
    m_m : 4-tuple of float
        Motor masses, kg (motor i on joint i's axis; motors 3 and 4 travel with the vertical stage).
    I_m : 4-tuple of float
        Rotor moments of inertia about the motor axis, kg m^2.
    k_r : 4-tuple of float
        Gear ratios: rotor speed over joint speed (rad/rad for revolute joints, rad/m for the
        prismatic joint 3).

    Raises
    ------
    ScaraValueError
        For a field that is not a real finite number (or four of them), outside its bounds, or for a
        set of masses and inertias whose inertia matrix is not positive definite everywhere.

    Notes
    -----
    Bounds (SI): ``1e-3 <= a1, a2 <= 100`` m (:data:`~scara.params.LENGTH_MIN`, :data:`~scara.params.LENGTH_MAX`);
    ``|l1|, ..., |l4| <= 100`` m; ``0 <= g0 <= 1000`` m/s^2; masses in ``[0, 1e6]`` kg and inertias
    in ``[0, 1e6]`` kg m^2; gear ratios non-zero with ``|k_r| <= 1e6``.

    Positive definiteness. ``B(q)`` depends on ``q`` only through ``c = cos(theta2)``, and affinely:
    with ``M = m_l3 + m_l4 + m_m3 + m_m4`` (the mass at the end of link 2),
    ``beta = I_l2 + I_l3 + I_l4 + I_m3 + I_m4 + m_l2 l2^2 + M a2^2`` and
    ``gamma = a1 (m_l2 l2 + M a2)``,

    * ``b11 = I_l1 + I_m1 k_r1^2 + I_m2 + m_l1 l1^2 + (m_l2 + m_m2 + M) a1^2 + beta + 2 gamma c``,
    * ``b12 = beta + I_m2 k_r2 + gamma c``, ``b22 = beta + I_m2 k_r2^2``,
    * ``b13 = b23 = I_m3 k_r3``, ``b33 = M + I_m3 k_r3^2``,
    * ``b14 = b24 = I_l4 + I_m4 k_r4``, ``b44 = I_l4 + I_m4 k_r4^2``, ``b34 = 0``.

    Since ``B(c)`` is affine in ``c`` and ``c`` ranges over ``[-1, 1]``, every ``B(c)`` is a convex
    combination of ``B(1)`` (``theta2 = 0``) and ``B(-1)`` (``theta2 = pi``); positive-definite
    matrices form a convex cone, so ``B(q)`` is positive definite for every ``q`` if and only if
    it is at ``theta2 = 0`` and ``theta2 = pi``. Moreover ``lambda_min(B(c))`` is concave and
    ``lambda_max(B(c))`` convex in ``c``, so the two extremes also bound the condition number over
    all ``q``. Explicitly (Schur complement on the decoupled joints 3 and 4): ``B > 0`` iff
    ``b33 > 0``, ``b44 > 0`` and the 2x2 matrix ``S(c) = A(c) - sigma [[1, 1], [1, 1]]``, with ``A``
    the upper-left block and ``sigma = b13^2 / b33 + b14^2 / b44``, is positive definite at
    ``c = 1`` and ``c = -1`` (``det S(c)`` is concave in ``c``, with ``-gamma^2`` as the coefficient
    of ``c^2``). The constructor refuses a set whose ``B`` at the two extremes has a smallest
    eigenvalue below ``1e-12`` (:data:`~scara.params.CONDITION_MAX`) times the largest: e.g. all masses and
    inertias zero, or a lone point mass on link 2 (singular at ``theta2 = 0`` and ``pi`` only).

    Examples
    --------
    >>> p = ScaraParameters()
    >>> p.a1, p.m_l[1]
    (0.5, 10.0)
    >>> p.with_payload(4.0).m_l[3] - p.m_l[3]
    4.0
    """

    a1: float = 0.5
    a2: float = 0.5
    l1: float = 0.25
    l2: float = 0.25
    l3: float = 0.10
    l4: float = 0.05
    g0: float = 9.81
    m_l: tuple = (15.0, 10.0, 3.0, 1.0)
    I_l: tuple = (0.35, 0.22, 0.005, 0.002)
    m_m: tuple = (5.0, 3.0, 1.5, 1.0)
    I_m: tuple = (3.0e-4, 1.0e-4, 2.0e-5, 1.0e-5)
    k_r: tuple = (50.0, 50.0, 2.0 * math.pi / 0.02, 20.0)
    _array: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for name in ("a1", "a2"):
            length = real_scalar(getattr(self, name), name, low=LENGTH_MIN, high=LENGTH_MAX, unit="m")
            object.__setattr__(self, name, length)
        for name in ("l1", "l2", "l3", "l4"):
            offset = real_scalar(getattr(self, name), name, low=-LENGTH_MAX, high=LENGTH_MAX, unit="m")
            object.__setattr__(self, name, offset)
        object.__setattr__(self, "g0", real_scalar(self.g0, "g0", nonnegative=True, high=G0_MAX, unit="m/s^2"))
        for name, top in _FOURS.items():
            values = real_array(getattr(self, name), name, shape=(4,), nonnegative=True, high=top)
            object.__setattr__(self, name, tuple(values.tolist()))
        k_r = real_array(self.k_r, "k_r", shape=(4,), low=-GEAR_MAX, high=GEAR_MAX)
        if np.any(k_r == 0):
            raise ScaraValueError(f"k_r (gear ratios) must be non-zero, got {self.k_r!r}")
        object.__setattr__(self, "k_r", tuple(k_r.tolist()))
        array = np.array([self._flat(name) for name in PARAMETER_NAMES], dtype=float)
        array.setflags(write=False)
        object.__setattr__(self, "_array", array)
        _check_definite(self)

    def _flat(self, name):
        if name[-1].isdigit() and name[:-1] in ("m_l", "I_l", "m_m", "I_m", "k_r"):
            return getattr(self, name[:-1])[int(name[-1]) - 1]
        return getattr(self, name)

    def as_array(self):
        """Flat parameter array ``P`` (27,), read-only, in the order of ``scara._generated.PARAMETER_NAMES``.

        Returns
        -------
        (27,) ndarray
            The flat parameters, read-only.
        """
        return self._array

    def replace(self, **changes):
        """A copy with some fields changed, e.g. ``p.replace(g0=0.0)``.

        Parameters
        ----------
        **changes
            Field names of :class:`~scara.ScaraParameters` and their new values (validated as by the constructor).

        Returns
        -------
        ScaraParameters
            The copy.

        Raises
        ------
        scara.errors.ScaraValueError
            If a name in ``changes`` is not a field, or a new value is refused by the field's check.
        """
        unknown = sorted(set(changes) - set(self.field_names()))
        if unknown:
            raise ScaraValueError(f"unknown ScaraParameters field(s) {unknown}; fields are {self.field_names()}")
        return replace(self, **changes)

    def with_payload(self, payload):
        """A copy with a point mass hung at the end-effector (on the wrist axis), kg.

        A point mass on the joint-4 axis adds to the wrist's mass and, on that axis, nothing to its
        inertia. The report's experiments hang an unknown 4 kg payload this way.

        Parameters
        ----------
        payload : float
            Payload mass, kg (>= 0).

        Returns
        -------
        ScaraParameters
            The copy with the payload in the wrist's mass and inertia.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``mass`` is not a real number in its range.
        """
        payload = real_scalar(payload, "payload", nonnegative=True, high=MASS_MAX, unit="kg")
        m_l = self.m_l[:3] + (self.m_l[3] + payload,)
        return replace(self, m_l=m_l)

    def to_dict(self):
        """Fields as a plain dict (tuples for the 4-vectors).

        Returns
        -------
        dict
            Field name -> value (tuples for the 4-vectors).
        """
        d = asdict(self)
        d.pop("_array", None)
        return d

    @classmethod
    def field_names(cls):
        """Names of the user-settable fields, tuple of str.

        Returns
        -------
        tuple of str
            The user-settable field names.
        """
        return tuple(f.name for f in fields(cls) if f.init)
