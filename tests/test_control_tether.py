"""The tethered tip's second-order response (:mod:`scara.control.tether`)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from scara.control.tether import tethered_response
from scara.errors import ScaraValueError


def test_tethered_response_matches_a_simulated_tip():
    """Integrate M x'' + D x' + K_P x = K_s (p - x) from rest at 0: the settled point and the overshoot."""
    M, D, KP, Ks, p = 2.0, 30.0, 300.0, 500.0, 0.1
    r = tethered_response(M_d=M, K_D=D, K_P=KP, spring=Ks)
    assert r["omega_n"] == pytest.approx(math.sqrt((KP + Ks) / M), rel=1e-15)
    zeta = r["zeta"]
    assert 0 < zeta < 1
    sol = solve_ivp(lambda t, y: [y[1], (Ks * (p - y[0]) - KP * y[0] - D * y[1]) / M], (0.0, 5.0), [0.0, 0.0],
                    rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(0.0, 5.0, 200001)
    x = sol.sol(t)[0]
    assert x[-1] == pytest.approx(r["share"] * p, rel=1e-8)
    overshoot = x.max() / x[-1] - 1.0  # the step response's overshoot is exp(-zeta pi / sqrt(1 - zeta^2))
    assert overshoot == pytest.approx(math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta**2)), rel=1e-6)


@pytest.mark.parametrize("kw, name", [({"M_d": 0.0}, "M_d"), ({"K_D": -1.0}, "K_D"), ({"K_P": True}, "K_P"),
                                      ({"spring": "5"}, "spring"), ({"K_P": 0.0, "spring": 0.0}, "K_P")])
def test_tethered_response_refuses_bad_values(kw, name):
    args = {"M_d": 2.0, "K_D": 30.0, "K_P": 300.0, "spring": 500.0, **kw}
    with pytest.raises(ScaraValueError, match=f"^{name}"):
        tethered_response(**args)
