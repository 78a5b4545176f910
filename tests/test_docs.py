import re
from pathlib import Path

import pytest

from cascade_theory.claims import ledger_markdown
from cascade_theory.outputs.apidoc import api_markdown

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_api_md_is_current():
    # regenerate with: cascade-theory docs --write
    assert (DOCS / "api.md").read_text(encoding="utf-8") == api_markdown()


def test_verification_md_is_current(ledger):
    # regenerate with: cascade-theory docs --write (or verify --markdown > docs/verification.md)
    assert (DOCS / "verification.md").read_text(encoding="utf-8") == ledger_markdown(ledger)


def test_verification_lists_disagreements_first(ledger):
    text = ledger_markdown(ledger)
    assert text.index("## Disagreements") < text.index("## All claims")
    for claim in ledger:
        if claim.status == "disagrees":
            assert f"### {claim.id}" in text


# ---- issue 19 item 13 and 14: the documents a new user reads ----
ROOT = DOCS.parent
PAPER = Path("/work/shared/seed/000_ec01b9cf4786bf60.txt")


def test_readme_lists_the_tutorial_and_the_api():
    readme = (ROOT / "README.md").read_text()
    for doc in ("docs/tutorial.md", "docs/api.md", "docs/changelog.md"):
        assert f"]({doc})" in readme, doc
        assert (ROOT / doc).exists(), doc


def test_readme_says_what_the_percentage_is():
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "an error of 0.05%" in readme and "95% interval" in readme


def test_tutorial_names_the_misprint_row_correctly():
    text = (DOCS / "tutorial.md").read_text()
    ordinal = re.search(r"The (\w+) row of the table, `d = 2, lam = 1, r = 0`", text).group(1)
    block = text[: text.index(ordinal)]
    rows = [line for line in block.splitlines() if re.match(r"\| \d", line)]
    position = [k for k, row in enumerate(rows, 1) if row.startswith("| 2 | 1 | 0 |")]
    words = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth"]
    assert words.index(ordinal) + 1 == position[0]


@pytest.mark.slow
def test_tutorial_documents_every_result_key():
    from cascade_theory.sim.run import simulate

    text = (DOCS / "tutorial.md").read_text()
    for scene in ("cascade-3d-hard-spheres-quick", "driven-2d-maxwell-quick"):
        for key in simulate(scene):
            assert f"`{key}`" in text, (scene, key)
    for name in ("result.json", "histogram.csv", "v_low,v_high,count", "energy_series"):
        assert name in text


def test_citation_license_and_changelog():
    import tomllib

    cff = (ROOT / "CITATION.cff").read_text()
    readme = (ROOT / "README.md").read_text()
    for needle in ("10.1103/PhysRevE.72.021302", "cond-mat/0504187", "021302"):
        assert needle in cff and needle in readme, needle
    assert readme.count("@article{") == 1 and readme.count("@software{") == 1
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert meta["license"]["text"] == "MIT" and "license: MIT" in cff
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert f"version: {meta['version']}" in cff
    assert "## Unreleased" in (DOCS / "changelog.md").read_text()


def printed_numbers(source: str) -> dict[str, str]:
    """LaTeX label -> printed equation number, counted as revtex numbers them."""
    text = "\n".join(re.sub(r"(?<!\\)%.*", "", line) for line in source.splitlines())
    text = text[text.index("\\begin{document}") :]

    def rows(body):  # split at \\ outside braces (\substack{a\\b} is one row)
        out, depth, cur, i = [], 0, "", 0
        while i < len(body):
            depth += {"{": 1, "}": -1}.get(body[i], 0)
            if depth == 0 and body.startswith("\\\\", i):
                out, cur, i = [*out, cur], "", i + 2
                continue
            cur, i = cur + body[i], i + 1
        return [*out, cur]

    token = re.compile(r"\\(begin|end)\{(equation|eqnarray\*?|align\*?|subequations)\}")
    n, sub, start, labels = 0, None, 0, {}
    for m in token.finditer(text):
        kind, env = m.groups()
        if env == "subequations":
            if kind == "begin":
                n, sub = n + 1, [n + 1, 0]
                head = re.match(r"\s*\\label\{([^}]*)\}", text[m.end() :])
                if head:
                    labels[head.group(1)] = str(n)
            else:
                sub = None
        elif kind == "begin":
            start = m.end()
        elif not env.endswith("*"):
            body = text[start : m.start()]
            for row in [body] if env == "equation" else rows(body):
                if re.search(r"\\nonumber|\\notag", row) or not row.strip():
                    continue
                if sub is not None:
                    sub[1] += 1
                    number = f"{sub[0]}{'abcdefgh'[sub[1] - 1]}"
                else:
                    n += 1
                    number = str(n)
                for label in re.findall(r"\\label\{([^}]*)\}", row):
                    labels[label] = number
    return labels


@pytest.mark.skipif(not PAPER.exists(), reason="the paper's LaTeX source is not here")
def test_index_equation_numbers_match_the_paper_source():
    counted = printed_numbers(PAPER.read_text())
    # recounted by listing the environments before \label{main}: 27 begins, two of them the
    # aligns inside the subequations (sp) and (ineq), every eqnarray with one numbered row;
    # (an-g) is the second row of the last subequations block
    assert counted["main"] == "25" and counted["an-g"] == "45b" and counted["sp"] == "16"
    table = (DOCS / "index.md").read_text().split("## Equation numbers")[1]
    shown = dict(re.findall(r"`([\w-]+)` \| \((\w+)\)", table))
    assert shown == counted
