from pathlib import Path

from cascade_theory.apidoc import api_markdown
from cascade_theory.claims import ledger_markdown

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
