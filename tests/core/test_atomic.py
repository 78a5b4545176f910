"""Output files: a symlink is written through, anything but a regular file is refused.

Issue 27, item 1: ``--out link.tex`` used to turn the link into a regular file (the
target kept its old content) and ``--out FIFO`` replaced the FIFO.  The expected
behaviour is the POSIX meaning of writing to a path: through a symlink to its target;
a folder, a FIFO or a device is not a file to replace.
"""

import os
from pathlib import Path

import pytest

from cascade_theory.core.atomic import output_target, write_atomic
from cascade_theory.core.params import ParameterError


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_a_symlink_is_written_through(tmp_path):
    real = tmp_path / "real" / "t.tex"
    real.parent.mkdir()
    real.write_text("old")
    link = tmp_path / "link.tex"
    link.symlink_to(real)
    write_atomic(link, "new")
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() == "new"
    assert leftovers(real.parent) == [] and leftovers(tmp_path) == []


def test_a_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.csv"
    link.symlink_to(tmp_path / "later.csv")
    write_atomic(link, "a,b")
    assert link.is_symlink() and (tmp_path / "later.csv").read_text() == "a,b"


@pytest.mark.parametrize("kind", ["fifo", "folder", "link to a fifo", "loop"])
def test_what_is_not_a_regular_file_is_refused_untouched(tmp_path, kind):
    path = tmp_path / "out"
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "link to a fifo":
        os.mkfifo(tmp_path / "pipe")
        path.symlink_to(tmp_path / "pipe")
    else:
        path.symlink_to(tmp_path / "other")
        (tmp_path / "other").symlink_to(path)
    with pytest.raises(ParameterError, match=r"^path = .* is not a regular file"):
        write_atomic(path, "x")
    with pytest.raises(ParameterError):
        output_target(path)
    if kind == "fifo":
        assert path.is_fifo()
    if kind == "link to a fifo":
        assert path.is_symlink() and (tmp_path / "pipe").is_fifo()
    assert leftovers(tmp_path) == []


def test_the_cli_writes_through_a_link_and_refuses_a_fifo_and_a_folder(cli, tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    (real / "t.tex").write_text("old")
    (tmp_path / "link.tex").symlink_to(real / "t.tex")
    table = ("table", "--d", "2", "--lam", "1", "--r", "0", "--digits", "6", "--format", "latex")
    out = cli.run(*table, "--out", "link.tex", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "link.tex").is_symlink()
    assert "4.14922" in (real / "t.tex").read_text()  # sigma(2, 1, 0) = 4.1492191666 (Sec. VI)
    os.mkfifo(tmp_path / "pipe")
    (tmp_path / "folder").mkdir()
    for target in ("pipe", "folder"):
        out = cli.run(*table, "--out", target, cwd=tmp_path)
        assert out.returncode == 2, out.stderr
        assert len(out.stderr.strip().splitlines()) == 1 and "not a" in out.stderr
        assert "Traceback" not in out.stderr
    assert (tmp_path / "pipe").is_fifo() and (tmp_path / "folder").is_dir()
    assert leftovers(tmp_path) == []
