"""Every collision model through every door (issue 25): the registry, the text round trip,
tables of models, the CLI's model lists, the mixture cascade as a scene, and the house rule
that no consumer outside ``collision/`` checks a model's class.

Reference values: an independent mpmath quadrature of Eq. (root) over Eq. (g)
(``root_by_quadrature``, written out in tests/collision/quadrature.py, not the package's
solver), the paper's model where a model reduces to it exactly, and Arb enclosures.
"""

import ast
import json
import sys
from fractions import Fraction
from pathlib import Path

import mpmath
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import cascade_theory as ct
from cascade_theory.collision import (
    AngleModel,
    PowerAngleLaw,
    RandomRestitutionModel,
    SoftPotentialModel,
    SpeciesMixture,
    UniformLaw,
    model_from_options,
    model_from_table,
    parse_model,
)
from cascade_theory.sim.scene import scene_from_dict
from tests.collision.quadrature import root_by_quadrature

PACKAGE = Path(__file__).resolve().parents[2] / "cascade_theory"


# -- the registry: one reader, and every model prints back to its text ---------------------
TEXTS = [
    "d=3 lam=1 r=1/2",
    "d=2 lam=-1/2 r=1/2",
    "d=3 lam=1 r=uniform:3/5:19/20",
    "d=5/2 lam=1/2 r=beta:2:3",
    "d=2 lam=0 r=values:1/5,4/5:weights:1/4,3/4",
    "d=3 lam=1 r=1/2 angle=power:2",
    "d=2 lam=0 r=1/10 masses=1,4 fractions=1/2,1/2 radii=1,3",
    "d=3 lam=1 r=viscoelastic:1/10:1/200",
]


@pytest.mark.parametrize("text", TEXTS)
def test_every_model_prints_back_to_its_text(text):
    model = parse_model(text)
    assert model.text() == text
    assert parse_model(model.text()).as_dict() == model.as_dict()


fractions = st.fractions(min_value=0, max_value=Fraction(19, 20), max_denominator=50)


@given(
    d=st.sampled_from(["1", "2", "3", "5/2"]),
    lam=st.fractions(min_value=Fraction(-9, 10), max_value=1, max_denominator=20),
    lo=fractions,
    width=fractions,
    k=st.fractions(min_value=0, max_value=3, max_denominator=4),
)
@example(d="3", lam=Fraction(0), lo=Fraction(0), width=Fraction(0), k=Fraction(0))
@example(d="1", lam=Fraction(-1, 2), lo=Fraction(19, 20), width=Fraction(1, 20), k=Fraction(1))
@settings(max_examples=40, deadline=None)
def test_text_round_trip_for_random_parameters(d, lam, lo, width, k):
    hi = min(lo + width, Fraction(19, 20))
    for r, extra in ((f"uniform:{lo}:{hi}", {}), (str(lo), {"angle": f"power:{k}"})):
        model = model_from_options(d, lam, r, **extra)
        again = parse_model(model.text())
        assert again.as_dict() == model.as_dict()


def test_cli_python_and_scene_read_one_spelling_alike(cli):
    from_cli = model_from_options("3", "1", "uniform:0.6:0.95")
    from_scene = model_from_table({"restitution": "uniform:0.6:0.95"}, 3, 1.0, "0")
    assert from_cli.as_dict() == from_scene.as_dict() == parse_model(from_cli.text()).as_dict()


def test_registry_refuses_what_does_not_combine():
    with pytest.raises(ct.ParameterError, match="one model at a time"):
        model_from_options(3, 1, "uniform:0:0.5", masses="1,2", fractions="0.5,0.5")
    with pytest.raises(ct.ParameterError, match="fractions"):
        model_from_options(3, 1, "0", masses="1,2")
    with pytest.raises(ct.ParameterError, match="unknown restitution law"):
        model_from_options(3, 1, "gauss:0:1")
    with pytest.raises(ct.ParameterError, match="model"):
        parse_model("d=3 lam=1 colour=red")


# -- defect 5: the Python API takes what the CLI takes -------------------------------------
@pytest.mark.slow
def test_sigma_reads_a_law_of_r_as_text():
    # the same number by the object (the API that worked before) and by Gauss-Legendre
    # nodes of the uniform law in the independent quadrature of Eq. (root)
    from tests.collision.quadrature import gauss_legendre_nodes

    by_text = ct.sigma(3, 1, "uniform:0.6:0.95", digits=15)
    by_object = ct.sigma(RandomRestitutionModel(3, 1, UniformLaw("0.6", "0.95")), digits=15)
    assert by_text == by_object
    nodes = gauss_legendre_nodes("0.6", "0.95")
    reference = root_by_quadrature(3, 1, nodes, guess=5.67, dps=20)
    assert abs(by_text - reference) < 1e-9


def test_sigma_takes_a_negative_lam_as_the_soft_potential():
    value = ct.sigma(3, -0.5, "0.5", digits=20)
    reference = root_by_quadrature(3, "-0.5", [("0.5", 1)], guess=4.04, dps=30)
    assert abs(value - reference) < mpmath.mpf(10) ** -18
    assert value == ct.sigma(SoftPotentialModel(3, "-0.5", "0.5"), digits=20)


def test_sigma_reads_sums_as_the_cli_does():
    assert ct.sigma(3, 1, "1-1e-3", digits=20) == ct.sigma(3, 1, "0.999", digits=20)


def test_restitution_model_is_exported():
    assert ct.restitution_model(3, 1, ct.collision.parse_law("0.5")).name == "paper"


# -- capabilities: asked, never read off the class -------------------------------------------
def test_capabilities_of_each_family():
    engines = {t: parse_model(t).engines for t in TEXTS}
    assert engines["d=3 lam=1 r=1/2"] == {"cascade", "gas", "bins"}
    assert engines["d=2 lam=-1/2 r=1/2"] == {"cascade"}  # the gas draws impacts uniformly
    assert "gas" in engines["d=2 lam=0 r=1/10 masses=1,4 fractions=1/2,1/2 radii=1,3"]
    assert "gas" not in engines["d=5/2 lam=1/2 r=beta:2:3"]  # a gas needs an integer d
    certifiable = {t: parse_model(t).certifiable for t in TEXTS}
    assert certifiable["d=3 lam=1 r=viscoelastic:1/10:1/200"] is False  # no exponent at all
    assert all(v for t, v in certifiable.items() if "viscoelastic" not in t)
    with pytest.raises(ct.ParameterError, match="cascade"):
        parse_model("d=2 lam=-1/2 r=1/2").kernel("gas")


def test_paper_reductions_give_the_papers_exponent():
    # degenerate parameters are the paper's model exactly: sigma agrees to every digit
    # of the paper's closed form (Eq. (main)) although each takes its own root function
    cases = [
        ("d=3 lam=1 r=uniform:1/2:1/2", "d=3 lam=1 r=1/2"),
        ("d=3 lam=1 r=1/2 angle=power:0", "d=3 lam=1 r=1/2"),
        ("d=2 lam=0 r=1/10 masses=3,3,3 fractions=1/4,1/4,1/2 radii=1,2,3", "d=2 lam=0 r=1/10"),
    ]
    for text, paper in cases:
        model = parse_model(text)
        assert model.paper_reduction().text() == paper
        assert abs(ct.sigma(model, digits=20) - ct.sigma(parse_model(paper), digits=20)) < 1e-19


def no_model_isinstance_outside_collision():
    """``(file, line)`` of every isinstance on a collision-model class outside collision/."""
    import cascade_theory.collision as collision

    classes = {
        name
        for name in collision.__all__
        if isinstance(getattr(collision, name), type)
        and issubclass(getattr(collision, name), collision.CollisionModel)
    }
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.parent.name == "collision":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance"):
                continue
            if len(node.args) < 2:
                continue
            names = {n.id for n in ast.walk(node.args[1]) if isinstance(n, ast.Name)}
            names |= {n.attr for n in ast.walk(node.args[1]) if isinstance(n, ast.Attribute)}
            if names & classes:
                found.append((str(path.relative_to(PACKAGE)), node.lineno))
    return found, classes


def test_no_consumer_checks_a_models_class():
    found, classes = no_model_isinstance_outside_collision()
    assert {"CollisionModel", "PaperModel", "SpeciesMixture", "AngleModel"} <= classes
    assert found == []


def test_the_class_check_finder_has_power(tmp_path, monkeypatch):
    # a consumer that checks the class is found
    bad = tmp_path / "cascade_theory"
    bad.mkdir()
    (bad / "consumer.py").write_text("def f(m):\n    return isinstance(m, PaperModel)\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", bad)
    found, _ = no_model_isinstance_outside_collision()
    assert found == [("consumer.py", 2)]


# -- defects 2-4: tables of models -----------------------------------------------------------
def significant(cell: str) -> int:
    return len(cell.replace("-", "").replace(".", "").lstrip("0"))


@pytest.mark.slow
def test_certified_model_table_prints_every_digit_it_claims(cli):
    res = cli.run(
        "table", "--d", "2,3", "--lam", "1", "--r", "uniform:0.6:0.95", "--digits", "12",
        "--certified", "--format", "csv",
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    lines = [line.split(",") for line in res.stdout.splitlines()[1:]]
    header, rows = lines[0], lines[1:]
    assert header[-3:] == ["sigma", "lower", "upper"]
    for row in rows:
        value, lower, upper = (mpmath.mpf(x) for x in row[-3:])
        assert significant(row[-3]) == 12  # exactly the digits claimed
        assert lower <= upper and abs(value - lower) < 1e-10 and abs(upper - value) < 1e-10
        # the printed 12 digits are the rounding of every point of the enclosure
        assert mpmath.nstr(lower, 12, strip_zeros=False) == row[-3]
        assert mpmath.nstr(upper, 12, strip_zeros=False) == row[-3]


def test_uncertified_mixed_lam_table_keeps_trailing_zeros():
    t = ct.model_table(
        [model_from_options(3, lam, "0.5") for lam in ("-0.5", "0", "1")], digits=7, workers=1
    )
    assert [significant(row[-1]) for row in t.rows] == [7, 7, 7]
    # lam = 1: sigma(3, 1, 1/2) = 5.437695108... (Eq. (main)); 7 digits end in a zero
    assert t.rows[-1][-1] == "5.437695"
    t8 = ct.model_table([model_from_options(2, 1, "0")], digits=13, workers=1)
    assert t8.rows[0][-1] == "4.149219166619"  # ref. (a) of the README, 13 digits


@pytest.mark.slow
def test_latex_table_of_a_law_has_numbers_in_every_numeric_column(cli):
    res = cli.run("table", "--d", "3", "--lam", "1", "--r", "uniform:0.6:0.95", "--format", "latex")
    assert res.returncode == 0, res.stderr
    body = res.stdout.split("\\midrule")[1].split("\\bottomrule")[0]
    for row in body.strip().splitlines():
        for cell in row.rstrip(" \\").split(" & "):
            float(cell)  # an S column holds numbers only
    assert "uniform:" not in body
    caption = next(line for line in res.stdout.splitlines() if "\\caption" in line)
    assert "random restitution coefficient" in caption and "random-restitution" not in caption
    assert "{$r_\\mathrm{lo}$} & {$r_\\mathrm{hi}$}" in res.stdout


def test_latex_table_of_a_mixture_has_masses_and_fractions_as_columns():
    t = ct.model_table(
        [model_from_options(2, 0, "0.1", masses="1,4", fractions="0.3,0.7")], digits=8, workers=1
    )
    assert t.headers == ("d", "lam", "r", "m_1", "m_2", "x_1", "x_2", "R_1", "R_2", "sigma")
    assert t.rows[0][:9] == ("2", "0", "0.1", "1", "4", "0.3", "0.7", "1", "1")


@pytest.mark.slow
def test_model_table_json_and_workers(cli):
    res = cli.run(
        "table", "--d", "2,3", "--lam", "1", "--r", "beta:2:3", "--digits", "8", "--json",
        "--workers", "2",
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    record = json.loads(res.stdout)
    assert [row["d"] for row in record["rows"]] == ["2", "3"]
    assert {"a", "b", "sigma"} <= set(record["rows"][0])


@pytest.mark.slow
def test_model_table_runs_on_the_executor_it_is_given():
    from concurrent.futures import ThreadPoolExecutor

    submitted = []

    class Recording(ThreadPoolExecutor):
        def submit(self, fn, *args, **kwargs):
            submitted.append(args)
            return super().submit(fn, *args, **kwargs)

    with Recording(1) as pool:
        models = [model_from_options(d, 1, "uniform:0.2:0.4") for d in (2, 3)]
        t = ct.model_table(models, digits=6, executor=pool)
    assert len(submitted) >= 1  # the work went to the executor, not a serial loop
    assert [row[0] for row in t.rows] == ["2", "3"]


# -- defect 6: --certified with lam across 0 ---------------------------------------------------
def test_certified_sigma_lists_mixing_models_and_lam(cli):
    res = cli.run(
        "sigma", "--d", "3", "--lam=-0.5,1", "--r", "0.5", "--certified", "--digits", "15"
    )
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) == 2
    for line, lam in zip(lines, ("-0.5", "1"), strict=True):
        lower, upper = line.split("certified [")[1].split("]")[0].split(", ")
        reference = root_by_quadrature(3, lam, [("0.5", 1)], guess=4.5, dps=25)
        assert mpmath.mpf(lower) <= reference <= mpmath.mpf(upper)


# -- defect 8: a mixture cascade as a scene -----------------------------------------------------
def test_a_cascade_scene_runs_a_species_mixture():
    from cascade_theory.sim.run import simulate

    scene = scene_from_dict(
        {
            "scene": {
                "name": "mix", "engine": "cascade", "d": 3, "lam": 0, "r": 0.5, "lines": 8000,
                "batches": 10, "v_min": 1e-6, "seed": 3,
            },
            "collision": {"masses": [1, 3], "fractions": ["0.8", "0.2"]},
            "observe": {"tail_exponent": True},
        }
    )  # fmt: skip
    res = simulate(scene)
    model = SpeciesMixture(3, 0, "0.5", [1, 3], ["0.8", "0.2"])
    exact = ct.sigma(model, digits=15)  # the Perron root of T(s), checked against Eq. (root)
    lo, hi = res["sigma_ci"]
    assert lo <= float(exact) <= hi
    # the tail amplitudes A ~ R^-1 y (Perron vector of T(s)^T), not the number fractions: a
    # run that ignored the masses would give shares 0.8, 0.2; 4 standard errors of 10 batches
    A0 = float(model.amplitudes(exact, 15)[0])
    share, sem = res["species_share"][0], res["species_share_sem"][0]
    assert abs(share - A0) < 4 * sem
    assert abs(0.8 - A0) > 8 * sem


def test_a_gas_only_key_is_refused_by_name_where_no_engine_runs_it():
    with pytest.raises(ct.ParameterError, match=r"collision\.angle_law"):
        scene_from_dict(
            {
                "scene": {"name": "x", "engine": "gas", "d": 2, "lam": 1},
                "collision": {"angle_law": "power:1"},
            }
        )


def test_angle_model_reduces_only_at_k_zero():
    assert AngleModel(3, 1, "0.5", PowerAngleLaw(1)).paper_reduction() is None
