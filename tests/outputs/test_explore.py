from fractions import Fraction

import mpmath
import numpy as np
import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import quasi_elastic_kappa, sigma
from cascade_theory.outputs.explore import Explorer, sigma_fast


@pytest.fixture(scope="module")
def explorer():
    return Explorer(3, 1, 0.5)


def test_sliders_drive_the_plot(explorer):
    explorer.set(d=2.0, lam=0.0, r=0.9)
    d, lam, r = explorer.values
    assert (d, lam, r) == (2.0, 0.0, 0.9)
    xs, ys = explorer.curve.get_data()
    for k in (0, 20, 40, 79):  # plotted sigma(r) against the exponent module
        ref = float(sigma(d, lam, float(xs[k]), digits=15))
        assert abs(ys[k] - ref) < 1e-10
    px, py = explorer.point.get_data()
    assert px[0] == r and abs(py[0] - float(sigma(2, 0, 0.9, digits=15))) < 1e-12
    text = explorer.readout.get_text()
    assert mpmath.nstr(sigma(2, 0, 0.9, digits=12), 12) in text


def test_band_asymptote_and_ms(explorer):
    explorer.set(d=3.0, lam=1.0, r=0.5)
    xs, ys = explorer.asymptote.get_data()
    kappa = float(quasi_elastic_kappa(3, 1))
    assert np.allclose(ys, 6 - kappa * (1 - xs))
    assert all(5 <= y <= 6 for y in explorer.curve.get_data()[1])  # inside the band
    _, ms = explorer.ms_line.get_data()
    assert ms[0] == pytest.approx(0, abs=1e-12)  # M_s = 0 at grazing impact
    assert ms[-1] < 0  # head-on: M_s < 0 for s > 1
    assert np.any(ms > 0)  # both signs (1 < s < 2, p > 0)


def test_one_dimension(explorer):
    explorer.set(d=1.0, lam=0.5)
    assert np.allclose(explorer.curve.get_data()[1], 2.5)  # Eq. (sigma-1d)
    assert len(explorer.asymptote.get_data()[0]) == 0  # kappa diverges at d = 1


def test_save_headless(explorer, tmp_path):
    out = explorer.save(tmp_path / "e.png")
    assert out.stat().st_size > 10000


def test_refusals():
    with pytest.raises(ParameterError, match="d = 11"):
        Explorer(11, 1, 0.5)
    with pytest.raises(ParameterError, match="r = 1"):
        Explorer(3, 1, 1)


def test_sigma_fast_agrees_with_sigma():
    rs = np.linspace(0, 0.999, 7)
    for d, lam in ((1.5, 0.5), (10.0, 1.0)):
        fast = sigma_fast(d, lam, rs)
        ref = [float(sigma(d, lam, float(r), digits=15)) for r in rs]
        assert np.max(np.abs(fast - ref)) < 1e-10


# -- the model view: binary mixtures (issue 14) --------------------------------------------------
@pytest.fixture(scope="module")
def mixture_explorer():
    from cascade_theory.outputs.explore import MixtureExplorer

    return MixtureExplorer(3, 1, 0.5, mass_ratio=10, x1=0.5, n=7)


@pytest.mark.slow
def test_mixture_view_curves_are_the_mixture_sigma(mixture_explorer):
    from cascade_theory.collision.species import SpeciesMixture

    mixture_explorer.set(mass_ratio=10, x1=0.3)
    d, lam, r, ratio, x1 = mixture_explorer.values
    assert (d, lam, r, x1) == (3.0, 1.0, 0.5, 0.3) and ratio == pytest.approx(10, rel=1e-12)
    xs, ys = mixture_explorer.x1_curve.get_data()
    for k in (0, 3, 6):  # plotted sigma(x1) against the mixture model at 15 digits
        x = {0: Fraction("0.01"), 3: Fraction("0.5"), 6: Fraction("0.99")}[k]
        assert float(xs[k]) == pytest.approx(float(x), abs=1e-12)
        model = SpeciesMixture(3, 1, "0.5", [1, 10], [x, 1 - x])
        assert abs(ys[k] - float(sigma(model, digits=15))) < 1e-8
    ms, ys = mixture_explorer.mass_curve.get_data()
    assert ms[0] == pytest.approx(0.01) and ms[-1] == pytest.approx(100)
    # equal masses (m2/m1 = 1, the middle point) give Eq. (main): sigma(3, 1, 0.5)
    assert ys[3] == pytest.approx(float(sigma(3, 1, "0.5", digits=15)), abs=1e-9)
    assert all(5 <= y <= 6 for y in ys)  # inside the proved band d + 1 + lam, d + 2 + lam


def test_mixture_view_point_and_readout(mixture_explorer):
    from cascade_theory.collision.species import SpeciesMixture

    mixture_explorer.set(mass_ratio=100, x1=0.1)
    ref = sigma(SpeciesMixture(3, 1, "0.5", [1, 100], ["0.1", "0.9"]), digits=12)
    assert mpmath.nstr(ref, 12) in mixture_explorer.readout.get_text()
    px, py = mixture_explorer.x1_point.get_data()
    assert px[0] == pytest.approx(0.1) and py[0] == pytest.approx(float(ref), abs=1e-11)
    # unequal masses move sigma off the paper's value 5.437695108... (Eq. (main))
    assert abs(float(ref) - float(sigma(3, 1, "0.5", digits=15))) > 1e-4


def test_mixture_view_refusals_and_save(mixture_explorer, tmp_path):
    from cascade_theory.outputs.explore import MixtureExplorer

    with pytest.raises(ParameterError, match="mass_ratio = 1000"):
        MixtureExplorer(3, 1, 0.5, mass_ratio=1000, n=3)
    with pytest.raises(ParameterError, match="x1 = 1"):
        mixture_explorer.set(x1=1)
    assert mixture_explorer.save(tmp_path / "m.png").stat().st_size > 10000


def test_mixture_widget_sliders_drive_the_panels():
    pytest.importorskip("ipywidgets")
    from cascade_theory.collision.species import SpeciesMixture
    from cascade_theory.outputs.explore_widgets import MixtureWidgetExplorer

    ex = MixtureWidgetExplorer(2, 0, 0, mass_ratio=1, x1=0.5, n=3)
    # equal masses: Eq. (main), Sec. V prints sigma = 3.19520 for d = 2, lam = 0, r = 0
    assert mpmath.nstr(ex.current_sigma, 6) == "3.1952"
    ex.sliders["x1"].value = 0.2
    ex.sliders["log10 m2/m1"].value = 1.0
    ref = sigma(SpeciesMixture(2, 0, 0, [1, 10], ["0.2", "0.8"]), digits=15)
    assert abs(ex.current_sigma - ref) < 1e-11
    assert ex.image.value[:4] == b"\x89PNG"
