"""Tests of the project's documentation: every citation of ``docs/<file>.md`` in the repository
points at a file and section that exist, relative markdown links resolve, and nothing points
outside the repository.

Citation forms (docs/DESIGN.md, "Citing these documents"): ``docs/MIA_HAND.md``, with a section
``docs/MIA_HAND.md, Timing)`` (words up to a closing parenthesis), ``docs/MIA_HAND.md,
"Wrist depth cameras"`` (quoted) or ``docs/MIA_HAND.md Table 4.2``; a cited section must be (part
of) a heading of the file. A quotation ``docs/MIA_HAND.md: "..."`` must appear in the file.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

#: Files whose text is scanned (source, docs, configs, notebooks, model files).
TEXT_SUFFIXES = {
    ".py",
    ".md",
    ".txt",
    ".yaml",
    ".yml",
    ".toml",
    ".cfg",
    ".ini",
    ".ipynb",
    ".dbc",
    ".xml",
    ".urdf",
}
TEXT_NAMES = {"Makefile", "LICENSE", "constraints.txt"}
#: Folders that are not the project's text: VCS, environments, caches, build and run outputs.
SKIP_DIRS = {"runs", "build", "dist", "venv", "site-packages", "node_modules", "__pycache__"}

#: A path outside the repository that the project must never name (spelled in parts so that this
#: file does not name it).
OUTSIDE = ("..", "/shared")

_CITATION = re.compile(r"docs/(?P<file>[A-Za-z0-9_\-]+\.md)(?P<rest>.{0,160})", re.DOTALL)
_QUOTED = re.compile(r'^,\s*"(?P<section>[^"\n]+)"')
_TABLE = re.compile(r"^\s+(?P<section>Table \d+(?:\.\d+)*)")
_WORDS = re.compile(r"^,\s*(?P<section>[A-Za-z][A-Za-z0-9 .\-]*?)\s*\)")
_QUOTATION = re.compile(r'^:\s*"(?P<quote>[^"\n]+)"')
_HEADING = re.compile(r"^#{1,6}\s+(?P<title>.+?)\s*#*\s*$")
_LINK = re.compile(r"\]\((?P<target>[^)\s]+)\)")


def _squash(text: str) -> str:
    """Lower case, single spaces: how headings, sections and quotations are compared."""
    return " ".join(text.lower().split())


def _joined(text: str) -> str:
    """Text with line breaks and comment leaders removed, so a citation broken over two comment
    or docstring lines reads as one line."""
    return re.sub(r"[ \t]*\n[ \t]*(?:#:?|//|\*(?!\*))?[ \t]*", " ", text)


def headings(markdown: str) -> list[str]:
    """The headings of a markdown text, outside fenced code blocks."""
    found, fenced = [], False
    for line in markdown.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        match = None if fenced else _HEADING.match(line)
        if match:
            found.append(match["title"])
    return found


def broken_citations(text: str, docs: dict[str, str]) -> list[str]:
    """What is wrong with the ``docs/<file>.md`` citations in ``text``.

    Args:
        text: any text (source, markdown, notebook JSON).
        docs: file name -> markdown text of every file in ``docs/``.

    Returns:
        One message per citation whose file, section or quotation does not exist.
    """
    problems = []
    for match in _CITATION.finditer(_joined(text)):
        name, rest = match["file"], match["rest"]
        if name not in docs:
            problems.append(f"docs/{name} does not exist; docs/ holds {', '.join(sorted(docs))}")
            continue
        section = next(
            (m["section"] for p in (_QUOTED, _TABLE, _WORDS) if (m := p.match(rest))), None
        )
        if section is not None:
            titles = [_squash(h) for h in headings(docs[name])]
            if not any(_squash(section) in title for title in titles):
                problems.append(f"docs/{name} has no section {section!r}")
        quotation = _QUOTATION.match(rest)
        if quotation and _squash(quotation["quote"]) not in _squash(docs[name]):
            problems.append(f"docs/{name} does not say {quotation['quote']!r}")
    return problems


def repository_files() -> Iterator[Path]:
    """The repository's text files, without VCS data, environments, caches and run outputs."""
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = [
            d
            for d in dirs
            if not d.startswith(".") and d not in SKIP_DIRS and not d.endswith(".egg-info")
        ]
        for name in files:
            path = Path(folder) / name
            if path.suffix in TEXT_SUFFIXES or name in TEXT_NAMES:
                yield path


def _docs() -> dict[str, str]:
    return {p.name: p.read_text(encoding="utf-8") for p in sorted(DOCS.glob("*.md"))}


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace")


def test_docs_folder_holds_the_design_and_the_hand_facts() -> None:
    docs = _docs()
    assert {"DESIGN.md", "MIA_HAND.md"} <= set(docs)
    for name, text in docs.items():
        assert headings(text), f"docs/{name} has no heading"


def test_every_citation_of_docs_resolves() -> None:
    docs = _docs()
    problems = []
    cited = 0
    for path in repository_files():
        if path == Path(__file__).resolve():
            continue  # this file's examples are broken on purpose
        text = _read(path)
        cited += len(_CITATION.findall(_joined(text)))
        problems += [f"{path.relative_to(ROOT)}: {p}" for p in broken_citations(text, docs)]
    assert not problems, "\n".join(problems)
    assert cited > 20  # the scan sees the code's citations (about 40)


def test_cited_sections_of_the_code_exist() -> None:
    """The sections the code names, each with the figure it cites."""
    mia = _squash(_docs()["MIA_HAND.md"])
    for heading, figure in (
        ("## Timing and control", "20-450 hz"),
        ("## Timing and control", "1-2 khz"),
        ("## Wrist depth cameras (seed 004, Table 4.2)", "0.45-3.0 m"),
        ("## Anchor results (seed 004 and DexPoint)", "64 x 64"),
        ("## Prensilia driver transmissions", "roughly 0.3 s and 0.5 s"),
    ):
        assert _squash(heading) in mia, heading
        section = mia.split(_squash(heading), 1)[1].split(" ## ", 1)[0]
        assert figure in section, (heading, figure)
    assert "20-50 hz control" in _squash(_docs()["DESIGN.md"])


def test_markdown_links_resolve() -> None:
    problems = []
    for path in repository_files():
        if path.suffix != ".md":
            continue
        for match in _LINK.finditer(_read(path)):
            target = match["target"].split("#", 1)[0]
            if not target or re.match(r"^[a-z]+:", target):
                continue  # an anchor in the same file, or a URL
            if not (path.parent / target).exists():
                problems.append(f"{path.relative_to(ROOT)}: link {target!r} does not exist")
    assert not problems, "\n".join(problems)


def test_nothing_points_outside_the_repository() -> None:
    outside = "".join(OUTSIDE)
    bare = re.compile(r"(?<![\w/])(?:MIA_HAND|DESIGN)\.md")
    problems = []
    for path in repository_files():
        if path == Path(__file__).resolve():
            continue  # this file names what it looks for
        text = _read(path)
        rel = path.relative_to(ROOT)
        for needle in (outside, "shared/docs", "shared/reference", "STYLE.md"):
            if needle in text:
                problems.append(f"{rel}: names {needle!r}")
        if re.search(r"(?<![\w-])seeds/", text):
            problems.append(f"{rel}: names 'seeds/'")
        if rel.parts[0] != "docs" and bare.search(text):
            problems.append(f"{rel}: names a design document without its docs/ folder")
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(docs/MIA_HAND.md, Timing)", []),
        ("(docs/MIA_HAND.md,\n    #: Timing).", []),
        ('docs/MIA_HAND.md, "Wrist depth cameras" (x)', []),
        ("docs/MIA_HAND.md Table 4.2)", []),
        ('(docs/MIA_HAND.md: "figure quoted")', []),
        ("see docs/MIA_HAND.md; and more", []),
        ("(docs/MIA_HAND.md, Weather)", ["docs/MIA_HAND.md has no section 'Weather'"]),
        ("docs/MIA_HAND.md Table 9.9)", ["docs/MIA_HAND.md has no section 'Table 9.9'"]),
        ('(docs/MIA_HAND.md: "not there")', ["docs/MIA_HAND.md does not say 'not there'"]),
        ("docs/NOPE.md", ["docs/NOPE.md does not exist; docs/ holds MIA_HAND.md"]),
    ],
)
def test_broken_citations_finds_missing_files_sections_and_quotations(
    text: str, expected: list[str]
) -> None:
    docs = {
        "MIA_HAND.md": "# Hand\n\n## Timing and control\n\n## Wrist depth cameras (Table 4.2)\n"
        "A figure quoted here.\n```\n# Weather\n```\n"
    }
    assert broken_citations(text, docs) == expected
