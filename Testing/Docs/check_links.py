#!/usr/bin/python3
"""Checks that the documentation's references resolve inside the repository.

- Every relative link in README.md, docs/ and the other READMEs names an existing file, and its
  #anchor, if any, a heading of that file (GitHub's anchors).
- Every citation of the numerics reference in the sources and docs ("docs/numerics.md 2.2",
  "docs/numerics.md section 6", "docs/numerics.md R6") names a section or a test id that the page
  has, and no file cites the numerics notes by their old name, which is no file of the repository.

Usage: check_links.py REPOSITORY_ROOT
"""

import pathlib
import re
import sys

MARKDOWN = ["README.md", "docs/**/*.md", "Data/README.md", "Benchmarks/README.md"]
SOURCES = ("*.cpp", "*.cxx", "*.h", "*.py", "*.md", "*.txt", "*.cmake", "*.sh", "*.xml.in")
SKIPPED_DIRS = {".git", "build", "shared"}
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$")
CITATION = re.compile(r"docs/numerics\.md(?:#[\w-]+)?[,:]?\s+(?:section\s+)?(\d+(?:\.\d+)?|[A-Z]\d+)\b")
REFERENCE_PAGE = "docs/numerics.md"
OLD_NAME = "NUMER" "ICS"  # split, so that this file does not cite it


def anchor(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    found, in_code = set(), False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            in_code = not in_code
        match = None if in_code else HEADING.match(line)
        if match:
            found.add(anchor(match.group(1)))
    return found


def check_links(root):
    problems = []
    files = sorted({p for pattern in MARKDOWN for p in root.glob(pattern)})
    for path in files:
        in_code = False
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if line.startswith("```"):
                in_code = not in_code
            if in_code:
                continue
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue  # http:, https:, mailto:
                where = "%s:%d" % (path.relative_to(root), number)
                file_part, _, fragment = target.partition("#")
                resolved = (path.parent / file_part).resolve() if file_part else path
                if "shared/" in target:
                    problems.append("%s: link outside the repository: %s" % (where, target))
                elif not resolved.exists():
                    problems.append("%s: broken link %s" % (where, target))
                elif fragment and resolved.suffix == ".md" and fragment not in anchors(resolved):
                    problems.append("%s: no heading #%s in %s" % (where, fragment, file_part or path.name))
    return problems


def numerics_targets(root):
    """The section numbers and test ids docs/numerics.md defines."""
    text = (root / REFERENCE_PAGE).read_text(encoding="utf-8")
    sections = set(re.findall(r"^#{2,3}\s+(\d+(?:\.\d+)?)\.?\s", text, re.M))
    tests = set(re.findall(r"^\|\s*([A-Z]\d+)\s*\|", text, re.M))
    return sections | tests


def source_files(root):
    for path in root.rglob("*"):
        if any(part in SKIPPED_DIRS or part.startswith("build") for part in path.relative_to(root).parts[:-1]):
            continue
        if path.is_file() and any(path.match(pattern) for pattern in SOURCES):
            yield path


def check_citations(root):
    problems = []
    targets = numerics_targets(root)
    cited = 0
    for path in sorted(source_files(root)):
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            where = "%s:%d" % (path.relative_to(root), number)
            if OLD_NAME in line:
                problems.append("%s: cites %s, which is %s now" % (where, OLD_NAME, REFERENCE_PAGE))
            for target in CITATION.findall(line):
                cited += 1
                if target not in targets:
                    problems.append("%s: docs/numerics.md has no section or test %s" % (where, target))
    return problems, cited


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1]).resolve()
    problems = check_links(root)
    citation_problems, cited = check_citations(root)
    problems += citation_problems
    for problem in problems:
        print(problem)
    if problems:
        return 1
    print("links resolve; %d numerics citations resolve" % cited)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
