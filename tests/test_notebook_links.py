"""Every link between the notebooks resolves: the file exists and, for ``file.ipynb#anchor``, a heading with that anchor.

JupyterLab gives each rendered Markdown heading the id ``textContent.replace(/ /g, "-")`` (``createHeaderId`` in
``@jupyterlab/rendermime``), and a link to ``other.ipynb#id`` opens the notebook and scrolls to the element with that
id. It looks the fragment up as the browser hands it over, percent-encoded and not decoded again, and reads a
fragment with ``=`` as ``kind=value``: so an anchor must be plain ASCII without spaces, ``%``, ``=`` or quotes, or the
link opens the notebook at its top. A heading with LaTeX in it has no predictable id (MathJax renders it).
"""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
START = NOTEBOOKS / "00_start_here.ipynb"

# [text](<target>) or [text](target); images and web links are not ours to check
LINK = re.compile(r"(?<!!)\[(?P<text>[^\]]*)\]\((?:<(?P<angled>[^>]*)>|(?P<plain>[^)\s]*))\)")
HEADING = re.compile(r"^(#{1,6})\s+(?P<text>.*?)\s*#*\s*$")
SAFE_ANCHOR = re.compile(r"^[A-Za-z0-9.,'()\-:;!?/_~+*@&\[\]$]+$")


def markdown_cells(path: Path) -> list[str]:
    return ["".join(c["source"]) for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "markdown"]


def heading_text(markdown: str) -> str:
    """The text JupyterLab shows for a heading's Markdown: code spans, emphasis and links reduced to their text."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", markdown)
    text = re.sub(r"`([^`]*)`", r"\1", text)
    text = re.sub(r"(\*\*|__|\*|_)(\S(?:.*?\S)?)\1", r"\2", text)
    return text


def headings(path: Path) -> list[str]:
    """Markdown headings of a notebook, outside fenced code blocks, as their rendered text."""
    found = []
    for source in markdown_cells(path):
        fenced = False
        for line in source.split("\n"):
            if line.lstrip().startswith("```"):
                fenced = not fenced
            m = None if fenced else HEADING.match(line)
            if m:
                found.append(heading_text(m.group("text")))
    return found


def anchors(path: Path) -> list[str]:
    return [h.replace(" ", "-") for h in headings(path)]


def links(path: Path) -> list[tuple[str, str]]:
    """(text, target) of every relative link in a notebook's Markdown."""
    out = []
    for source in markdown_cells(path):
        for m in LINK.finditer(source):
            target = m.group("angled") if m.group("angled") is not None else m.group("plain")
            if not re.match(r"^[a-z][a-z0-9+.-]*:", target) and target:
                out.append((m.group("text"), target))
    return out


def dead_links(path: Path) -> list[str]:
    """Why each relative link of the notebook at ``path`` would not lead where it says (empty if all resolve)."""
    problems = []
    for text, target in links(path):
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        if not dest.is_file():
            problems.append(f"[{text}]({target}): no file {dest}")
            continue
        if not anchor:
            continue
        if "$" in anchor or not SAFE_ANCHOR.match(anchor) or "=" in anchor:
            problems.append(f"[{text}]({target}): the anchor {anchor!r} has characters JupyterLab cannot follow")
            continue
        have = anchors(dest) if dest.suffix == ".ipynb" else []
        if anchor not in have:
            near = [a for a in have if a.lower()[:12] == anchor.lower()[:12]]
            problems.append(
                f"[{text}]({target}): {dest.name} has no heading with anchor {anchor!r}"
                + (f" (did you mean {near[0]!r}?)" if near else "")
            )
        elif have.count(anchor) > 1:
            problems.append(f"[{text}]({target}): {dest.name} has {have.count(anchor)} headings with anchor {anchor!r}")
    return problems


def test_the_errata_table_links_every_row_to_a_heading():
    rows = [line for source in markdown_cells(START) for line in source.split("\n") if re.match(r"^\| \d+ \|", line)]
    assert len(rows) >= 33
    for row in rows:
        targets = [t for _, t in links_in(row)]
        assert any(".ipynb#" in t for t in targets), f"errata row without a link to its evidence: {row[:80]}"


def links_in(text: str) -> list[tuple[str, str]]:
    return [(m.group("text"), m.group("angled") or m.group("plain")) for m in LINK.finditer(text)]


@pytest.mark.parametrize("path", sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")), ids=lambda p: p.stem)
def test_no_dead_links(path):
    assert dead_links(path) == []


# the course notebooks 01-05 (as tests/test_notebook_course.py); 06, on the real arm, has no exercise notebook
@pytest.mark.parametrize("path", sorted(NOTEBOOKS.glob("0[1-5]_*.ipynb")), ids=lambda p: p.stem)
def test_each_notebook_links_to_its_exercise_master(path):
    master = f"exercises/ex{path.stem}.ipynb"
    assert master in [t for _, t in links(path)], f"{path.name} does not link to {master}"


def test_heading_anchors_follow_jupyterlab():
    assert heading_text("2. The `robot.fk` **way**, Eqs. 2-6") == "2. The robot.fk way, Eqs. 2-6"
    assert heading_text("A [link](x.ipynb) and *emphasis*") == "A link and emphasis"


def test_a_dead_link_is_reported(tmp_path):
    (tmp_path / "a.ipynb").write_text(
        json.dumps(
            {
                "cells": [
                    {
                        "cell_type": "markdown",
                        "source": [
                            "## 1. Real heading\n",
                            "[ok](<a.ipynb#1.-Real-heading>) ",
                            "[gone](<a.ipynb#1.-Other>) [file](b.ipynb) ",
                            "[dash](<a.ipynb#1.-Real–heading>) [web](https://example.org)",
                        ],
                    }
                ]
            }
        )
    )
    problems = dead_links(tmp_path / "a.ipynb")
    assert len(problems) == 3
    assert "no heading with anchor '1.-Other'" in problems[0] and "no file" in problems[1]
    assert "characters JupyterLab cannot follow" in problems[2]
