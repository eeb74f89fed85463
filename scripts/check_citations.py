#!/usr/bin/env python3
"""Checks that every paragraph citation in the repository resolves.

Code, params.yaml and the READMEs cite measurements by paragraph name:
  README "Timing and memory figures"          -> a heading or bold paragraph of README.md
  tests/suite/README.md "Step-up adaptation"  -> one of tests/suite/README.md (or tests/timing/)
  the record's "X", paragraph "X" (inside the three READMEs) -> any of them
A citation resolves when the quoted text (whitespace and comment markers of a wrapped line
collapsed) is a `#` heading or a `**bold**` paragraph opener of the target file, or its start
up to a word boundary. Prints every citation that does not, with file and line, and exits 1 if any.

  scripts/check_citations.py [REPO_ROOT]     (exit 0 all resolve, 1 some do not, 77 not a git checkout)
"""
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(
    sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
TARGETS = ("README.md", "tests/suite/README.md", "tests/timing/README.md")

# A citation may wrap onto the next line of a comment: "... the riser's\n  // retry".
WRAP = r"\n\s*(?:///?|#)?\s*"
QUOTED = r'"(?P<q>(?:[^"\n]|' + WRAP + r'){1,200}?)"'
CITATION = re.compile(
    r"(?P<path>(?<![\w/.])README(?:\.md)?|tests/(?:suite|timing)/README\.md|the record's|paragraph)"
    r",?\s*(?:" + WRAP + r")?" + QUOTED)


def names(path):
    """Headings and bold paragraph openers (a paragraph's or a list item's first words) of a
    markdown file, whitespace collapsed."""
    out = []
    prev = ""
    for line in open(os.path.join(ROOT, path), encoding="utf-8"):
        m = re.match(r"#+\s+(.*)", line)
        if not m and (prev.strip() == "" or line.lstrip().startswith("- ")):
            m = re.match(r"\s*(?:- )?\*\*([^*]+)\*\*", line)
        if m:
            out.append(" ".join(m.group(1).split()))
        prev = line
    return out


def resolves(quoted, name):
    """The citation names the heading or paragraph: all of it, or its start up to a word
    boundary (a long name may be cited by its first words)."""
    if not name.startswith(quoted):
        return False
    rest = name[len(quoted):]
    return rest == "" or not (rest[0].isalnum() or rest[0] in "'_")


def main():
    known = {t: names(t) for t in TARGETS}
    every = [n for t in TARGETS for n in known[t]]
    try:
        files = subprocess.run(["git", "-C", ROOT, "ls-files", "--cached", "--others",
                                "--exclude-standard"], capture_output=True, text=True,
                               check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        print(f"check_citations: {ROOT} is not a git checkout, nothing checked")
        return 77
    bad = 0
    checked = 0
    for f in files:
        if f == "scripts/check_citations.py" or not f.endswith(
                (".md", ".cpp", ".hpp", ".h", ".yaml", ".txt", ".cmake", ".py", ".sh")):
            continue
        try:
            text = open(os.path.join(ROOT, f), encoding="utf-8").read()
        except (UnicodeDecodeError, FileNotFoundError):
            continue
        for m in CITATION.finditer(text):
            path = m.group("path")
            if path in ("the record's", "paragraph"):
                # Inside the READMEs only: a paragraph of any of them (they cite each other).
                if f not in TARGETS:
                    continue
                path = "any README"
            elif path in ("README", "README.md"):
                path = "README.md"
            quoted = " ".join(re.sub(WRAP, " ", m.group("q")).split())
            checked += 1
            pool = every if path == "any README" else known[path]
            if not any(resolves(quoted, n) for n in pool):
                line = text.count("\n", 0, m.start()) + 1
                print(f'{f}:{line}: {path} has no heading or paragraph "{quoted}"')
                bad += 1
    print(f"check_citations: {checked} citations, {bad} unresolved")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
