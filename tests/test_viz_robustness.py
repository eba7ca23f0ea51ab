"""The robustness study's figures draw the distributions and rankings they claim, legibly (Agg backend)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from scara.errors import ScaraValueError  # noqa: E402
from scara.experiments import robustness as rb  # noqa: E402
from scara.viz import robustness as vr  # noqa: E402
from scara.viz import style  # noqa: E402


@pytest.fixture(scope="module")
def rows():
    """Ten plants per controller with made-up metrics; one adaptive run diverged."""
    plants = rb.draw_plants(10, seed=2)
    out = []
    for k, c in enumerate(rb.CONTROLLERS):
        t = plants.assign(controller=c)
        t["position_max"] = 1e-3 * (k + 1) * (0.2 + t["payload"] / 8.0)
        for j in range(4):
            t[f"torque_peak_{j + 1}"] = (j + 1) * (1.0 + t["payload"])
        t["outcome"] = "ok"
        out.append(t)
    table = pd.concat(out, ignore_index=True)
    table.loc[25, ["position_max", "outcome"]] = [np.nan, "diverged"]
    return table


def _small(fig):
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    w = fig.get_figwidth()
    small = [t.get_text() for t in texts if style.shown_px(t.get_fontsize(), w, style.DPI) < style.MIN_TEXT_PX]
    return len(texts), small


def test_error_cdf_steps_to_the_fraction_of_runs_that_finished(rows):
    fig = vr.plot_error_cdf(rows, spec=2e-3)
    ax = fig.axes[0]
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["computed torque", "robust", "adaptive", "specification 2 mm"]
    assert lines[3].get_xdata()[0] == pytest.approx(2.0)
    for ln, k, top in zip(lines[:3], range(3), (1.0, 1.0, 0.9)):
        x, y = ln.get_xdata(), ln.get_ydata()
        assert y[-1] == pytest.approx(top) and np.all(np.diff(y) >= 0)  # the diverged run never arrives
        assert x.max() == pytest.approx(1e3 * np.nanmax(rows[rows["controller"] == rb.CONTROLLERS[k]]["position_max"]))
    assert ax.get_xscale() == "log"
    n, small = _small(fig)
    assert n >= 6 and not small


def test_torque_cdf_has_a_panel_per_joint(rows):
    fig = vr.plot_torque_cdf(rows)
    assert len(fig.axes) == 4
    for j, ax in enumerate(fig.axes):
        assert len(ax.get_lines()) == 3
        assert ax.get_lines()[0].get_xdata().max() == pytest.approx((j + 1) * (1.0 + rows["payload"].max()))
    n, small = _small(fig)
    assert n >= 10 and not small


def test_influence_bars_put_the_strongest_parameter_on_top(rows):
    inf = rb.parameter_influence(rows)
    fig = vr.plot_influence(inf)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels[-1] == "payload" and len(labels) == 17  # barh draws the first row at the bottom
    bars = ax.patches
    assert len(bars) == 3 * 17
    assert max(b.get_width() for b in bars) == pytest.approx(1.0)  # every metric above grows with the payload
    n, small = _small(fig)
    assert n >= 20 and not small


def test_worst_plant_figure_draws_both_runs():
    worst = rb.uncertain_run("robust", payload=8.0, duration=1.0)
    nominal = rb.uncertain_run("robust", duration=1.0)
    fig = vr.plot_worst(worst, nominal, "robust")
    a, b, spec = fig.axes[0].get_lines()
    assert a.get_ydata()[-1] > b.get_ydata()[-1] > 0  # twice the payload, a larger sag
    assert spec.get_ydata()[0] == pytest.approx(1.0)  # mm
    with pytest.raises(ScaraValueError, match="^labels"):
        vr.plot_worst(worst, nominal, "robust", labels="worst")


def test_bad_tables_are_refused(rows):
    with pytest.raises(ScaraValueError, match="^rows"):
        vr.plot_error_cdf(pd.DataFrame({"x": [1.0]}))
    with pytest.raises(ScaraValueError, match="^metric"):
        vr.plot_error_cdf(rows, metric="position_rms")
    with pytest.raises(ScaraValueError, match="^influence"):
        vr.plot_influence(rows)


def test_uncertainty_table_lists_every_parameter_with_its_range():
    lines = vr.uncertainty_table().splitlines()
    assert len(lines) == 2 + 17
    payload = next(line for line in lines if line.startswith("| `payload`"))
    assert "$U(0, 8)$" in payload and "| kg |" in payload
    link1 = next(line for line in lines if line.startswith("| `m_scale_1`"))
    assert "$U(0.8, 1.2)$" in link1 and "15 kg" in link1  # the factor multiplies the book's 15 kg
    assert "$U(0, 10)$ | N |" in next(line for line in lines if line.startswith("| `coulomb_3`"))
