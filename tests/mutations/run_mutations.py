"""Mutation report (issue 18, item 6): does the test suite catch physically wrong code?

Copies the repository (tracked and untracked, not ignored, files) to a temporary
folder, applies one mutation of ``mutations.toml`` at a time to the copy, runs the
mutation's test files there (``pytest -x``, with a timeout) and records the outcome:
``caught`` (a test failed), ``survived`` (all passed), ``timeout`` or ``error``
(pytest could not run).  The working tree is never modified.  A baseline run without
mutation must pass first, else the report would mean nothing.

Not collected by pytest (no ``test_`` prefix) and not run in CI: it is slow.

Usage::

    python tests/mutations/run_mutations.py [--only ID ...] [--timeout S] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

__all__ = ["apply_mutation", "copy_repository", "main", "run_tests"]

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def copy_repository(target: Path) -> Path:
    """Copy the repository's tracked and untracked (not ignored) files to ``target``."""
    listed = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for raw in filter(None, listed):
        rel = Path(raw.decode())
        src = ROOT / rel
        if src.is_file():
            (target / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target / rel)
    return target


def apply_mutation(repo: Path, mutation: dict) -> None:
    """Apply the replacements of ``mutation`` to its file in ``repo`` (exact counts checked)."""
    path = repo / mutation["file"]
    text = path.read_text(encoding="utf-8")
    for old, new in mutation["replace"]:
        found = text.count(old)
        if found != mutation.get("count", 1):
            raise ValueError(f"{mutation['id']}: {old!r} occurs {found} times in {path}")
        text = text.replace(old, new)
    path.write_text(text, encoding="utf-8")


def run_tests(repo: Path, tests: list[str], timeout: float) -> dict:
    """Run ``pytest -x`` on ``tests`` inside ``repo``; returns outcome, first failure, time."""
    env = {**os.environ, "PYTHONPATH": str(repo), "NUMBA_CACHE_DIR": str(repo / ".numba")}
    # one process (-n 0): under pytest-xdist a stop at the first failure exits with 2
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p", "no:cacheprovider", *tests]
    start = time.perf_counter()
    try:
        done = subprocess.run(
            ["nice", "-n", "10", *cmd],
            cwd=repo,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return {"outcome": "timeout", "first_failure": None, "seconds": timeout}
    seconds = time.perf_counter() - start
    failed = re.findall(r"^FAILED (\S+)", done.stdout, flags=re.M)
    outcome = "caught" if failed else {0: "survived", 1: "caught"}.get(done.returncode, "error")
    tail = done.stdout.strip().splitlines()[-1:] if done.stdout.strip() else [done.stderr[-300:]]
    return {
        "outcome": outcome,
        "first_failure": failed[0] if failed else None,
        "summary": tail[0] if tail else "",
        "seconds": round(seconds, 1),
    }


def _report_line(mutation: dict, result: dict) -> str:
    caught_by = result.get("first_failure") or ""
    return (
        f"| {mutation['id']} | {mutation['what']} | {result['outcome']} | {caught_by} "
        f"| {result['seconds']:.0f} |"
    )


def main(argv=None) -> int:
    """Run the mutations; print a markdown table; optionally write the results as JSON."""
    parser = argparse.ArgumentParser(prog="run_mutations.py")
    parser.add_argument("--only", nargs="*", default=None)
    parser.add_argument("--timeout", type=float, default=600.0)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    mutations = tomllib.loads((HERE / "mutations.toml").read_text())["mutation"]
    if args.only:
        mutations = [m for m in mutations if m["id"] in args.only]
    results = []
    with tempfile.TemporaryDirectory(prefix="mutations-") as tmp:
        pristine = copy_repository(Path(tmp) / "pristine")
        files = sorted({t for m in mutations for t in m["tests"]})
        base = run_tests(pristine, files, args.timeout)
        print(f"baseline ({len(files)} files): {base['outcome']} {base.get('summary', '')}")
        if base["outcome"] != "survived":
            print("the unmutated copy fails its tests: no report", file=sys.stderr)
            return 1
        for mutation in mutations:
            work = Path(tmp) / mutation["id"]
            shutil.copytree(pristine, work, ignore=shutil.ignore_patterns(".numba"))
            apply_mutation(work, mutation)
            result = run_tests(work, [*mutation["tests"], mutation["file"]], args.timeout)
            results.append({"id": mutation["id"], "what": mutation["what"], **result})
            print(_report_line(mutation, result), flush=True)
            shutil.rmtree(work)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
