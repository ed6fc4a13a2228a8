"""Every shell and Python block of README.md and docs/*.md runs, as a reader would run it.

Blocks run in a fresh folder holding a copy of examples/, in file order: the Python blocks of
one file share a namespace (a later block uses what an earlier one made), the shell blocks run
under ``bash -euo pipefail`` with this interpreter's ``envmap`` and ``envmap-render`` first on
PATH. A block preceded by ``<!-- not run by tests/python/test_docs.py: <reason> -->`` is
skipped, for the stated reason (the quick start's make targets build the very project under
test). A failing block fails its test with the block and its output.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(
    r"(?P<marker><!-- not run by tests/python/test_docs\.py: [^>]+ -->\n)?"
    r"^```(?P<lang>sh|python)\n(?P<body>.*?)^```$",
    re.M | re.S,
)


def _blocks(path: Path) -> list[tuple[str, str, int]]:
    """(language, code, line) of every runnable block."""
    text = path.read_text()
    return [
        (m["lang"], m["body"], text.count("\n", 0, m.start("body")) + 1)
        for m in BLOCK.finditer(text)
        if not m["marker"]
    ]


def test_the_docs_have_runnable_blocks() -> None:
    # The README's API and command-line blocks, compare.md's example: if the pattern stopped
    # matching, every test below would pass vacuously.
    assert len(_blocks(ROOT / "README.md")) >= 4
    assert _blocks(ROOT / "docs" / "compare.md")


@pytest.mark.slow
@pytest.mark.parametrize("doc", [d for d in DOCS if _blocks(d)], ids=lambda d: d.name)
def test_every_block_runs(doc: Path, tmp_path: Path) -> None:
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    env["ENVMAP_CACHE_DIR"] = str(tmp_path / "cache")
    namespace: dict[str, object] = {"__name__": "__docs__"}
    cwd = Path.cwd()
    os.chdir(tmp_path)
    try:
        for lang, code, line in _blocks(doc):
            where = f"{doc.name}:{line}"
            if lang == "sh":
                run = subprocess.run(
                    ["bash", "-euo", "pipefail", "-c", code],
                    cwd=tmp_path,
                    env=env,
                    capture_output=True,
                    text=True,
                    timeout=600,
                )
                assert run.returncode == 0, f"{where} failed:\n{code}\n{run.stdout}\n{run.stderr}"
            else:
                try:
                    exec(compile(code, where, "exec"), namespace)
                except Exception as exc:  # the block and what it raised, as the reader sees it
                    pytest.fail(f"{where} failed:\n{code}\n{type(exc).__name__}: {exc}")
    finally:
        os.chdir(cwd)
