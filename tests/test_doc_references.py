"""Every pointer into docs/decisions.md names a section that is there (issue 27: the decisions by topic).
A pointer is `decisions.md, "Title"` (or `decisions.md "Title"`, `decisions.md ("Title")`) anywhere in the
code, the tests, the scripts or the docs, possibly across a line break; "Title" must begin a section's
heading, as the references shorten them ("Speed" for "Speed: what the search keeps, ...")."""

import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
POINTER = re.compile(r'decisions\.md[,;:]?\s*\(?\s*"([^"]{2,160})"')


def _headings():
    text = (REPO / "docs" / "decisions.md").read_text()
    return [" ".join(line[3:].split()) for line in text.splitlines() if line.startswith("## ")]


def _tracked():
    files = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True).stdout.split()
    return [REPO / f for f in files if f.endswith((".cpp", ".hpp", ".py", ".md", ".toml", ".sh", ".txt", ".in"))
            and f != "tests/test_doc_references.py"]  # this file's own examples


def test_every_pointer_names_a_section():
    headings = _headings()
    assert len(headings) == len(set(headings)), "two sections share a title"
    missing = []
    for path in _tracked():
        if not path.is_file():
            continue
        text = path.read_text(errors="replace")
        for m in POINTER.finditer(text):
            title = " ".join(re.sub(r"\n\s*(?:///|//|#|\*)?", " ", m.group(1)).split())  # a comment's line break
            if not any(h.startswith(title) for h in headings):
                line = text.count("\n", 0, m.start()) + 1
                missing.append(f"{path.relative_to(REPO)}:{line}: {title!r}")
    assert not missing, "\n".join(missing)
