"""The phi_d figures (cascade_theory.outputs.plots_cooling): registered, drawn from small inputs."""

import pytest

from cascade_theory.outputs import plots, plots_cooling

PNG = b"\x89PNG"

NAMES = {
    "phi-d-vs-phi1": plots_cooling.plot_phi_d_vs_phi1,
    "phi-d-small-x": plots_cooling.plot_phi_d_small_x,
    "phi-d-large-x": plots_cooling.plot_phi_d_large_x,
    "phi-d-prefactor": plots_cooling.plot_phi_d_prefactor,
}


def test_the_four_figures_are_registered():
    # the names of docs/figures/phi-d-*.png, each mapped to its function
    for name, fn in NAMES.items():
        assert plots.FIGURES[name][0] is fn


@pytest.mark.parametrize(
    ("fn", "kwargs"),
    [
        (plots_cooling.plot_phi_d_vs_phi1, {"lams": ("1",), "ds": (1, 3), "n_x": 5}),
        (plots_cooling.plot_phi_d_small_x, {"lams": ("1",), "ds": (3,), "n_y": 5}),
        (plots_cooling.plot_phi_d_large_x, {"lams": ("1",), "ds": (3,), "n_y": 5}),
        (plots_cooling.plot_phi_d_prefactor, {"ds": (1, 3), "n_x": 5}),
    ],
)
def test_each_figure_draws_from_small_inputs(tmp_path, fn, kwargs):
    out = fn(tmp_path / "f.png", **kwargs)
    assert out == tmp_path / "f.png"
    assert out.read_bytes().startswith(PNG)
    # written atomically (a hidden temporary renamed): nothing else is left in the folder
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


def test_svg_by_suffix(tmp_path):
    out = plots_cooling.plot_phi_d_prefactor(tmp_path / "f.svg", ds=(3,), n_x=3)
    assert b"<svg" in out.read_bytes()[:500]


def test_cli_lists_them(cli):
    proc = cli.run("plot", "--list")
    assert proc.returncode == 0, proc.stderr
    for name in NAMES:
        assert name in proc.stdout
