#!/usr/bin/python3
"""The repository's front door and its docs pages hold together.

- README.md stays a short front door: at most 300 lines.
- Every relative link in README.md and docs/*.md names a file or folder of the repository,
  and every #anchor a heading of the page it points to (GitHub's heading ids).
- None of them sends the reader outside the repository for the world's rules: the
  repository stands on its own (docs/world.md holds them).
- Nor does any other file outside tests/ (code comments, svc.proto, scripts, the clients'
  READMEs): they cite docs/world.md, never SPEC.md, the paper's file or ../shared.

Usage: check_docs.py [REPOSITORY_ROOT]
"""
import os
import re
import sys
import unittest

ROOT = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("-")
                       else os.path.join(os.path.dirname(__file__), "..", ".."))
MAX_README_LINES = 300

LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")
# What a page of this repository must never point to for the rules: the shared folder
# beside the checkout, the rules page that lives there, or the paper's file.
OUTSIDE = re.compile(r"\.\./shared/|/work/shared|SPEC\.md|\bSPEC\b|SVC-A2C\.txt")
# Paths beside the checkout that are not rules and may be named: the vendored Python packages
# the tests put on PYTHONPATH when present, and the image builder scripts/container-check.sh
# runs (SVC_OCI_TOOL overrides it).
ALLOWED_OUTSIDE = ("../shared/vendor", "../shared/tools/")
# Folders the repository-wide scan skips: tests may name ../shared/vendor (ALLOWED_OUTSIDE),
# and a build tree (any folder holding CMakeCache.txt) is not source.
SKIPPED_TOP = {"tests", ".git"}


def pages():
    out = [os.path.join(ROOT, "README.md")]
    docs = os.path.join(ROOT, "docs")
    out += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    return out


def repository_files():
    """Every text file of the source tree outside tests/ and build trees."""
    for top, dirs, files in os.walk(ROOT):
        rel = os.path.relpath(top, ROOT)
        if rel == ".":
            dirs[:] = [d for d in dirs if d not in SKIPPED_TOP]
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d != "__pycache__"
                         and not os.path.exists(os.path.join(top, d, "CMakeCache.txt")))
        for f in sorted(files):
            path = os.path.join(top, f)
            try:
                with open(path, encoding="utf-8") as fh:
                    text = fh.read()
            except (UnicodeDecodeError, OSError):
                continue  # images and other binaries
            if "\0" not in text:
                yield path, text


def outside_citations(lines, where):
    problems = []
    for number, line in lines:
        cleaned = line
        for allowed in ALLOWED_OUTSIDE:
            cleaned = cleaned.replace(allowed, "")
        if OUTSIDE.search(cleaned):
            problems.append(f"{where}:{number}: {line.strip()}")
    return problems


def prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield number, line


def slug(heading):
    """GitHub's id of a heading: its text, lower case, without punctuation, spaces as '-'."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link's text
    text = text.replace("`", "").replace("*", "")
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    seen = {}
    out = set()
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for _, line in prose_lines(text):
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        base = slug(m.group(2))
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


class Docs(unittest.TestCase):
    def test_readme_is_a_short_front_door(self):
        with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
            lines = f.read().splitlines()
        self.assertLessEqual(len(lines), MAX_README_LINES,
                             f"README.md has {len(lines)} lines; move the detail into docs/")

    def test_relative_links_resolve(self):
        problems = []
        anchor_cache = {}
        for page in pages():
            with open(page, encoding="utf-8") as f:
                text = f.read()
            where = os.path.relpath(page, ROOT)
            for number, line in prose_lines(text):
                for target in LINK.findall(line):
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto:, ...
                        continue
                    path, _, anchor = target.partition("#")
                    full = os.path.normpath(os.path.join(os.path.dirname(page), path)) \
                        if path else page
                    if not full.startswith(ROOT + os.sep) and full != ROOT:
                        problems.append(f"{where}:{number}: {target} leaves the repository")
                        continue
                    if not os.path.exists(full):
                        problems.append(f"{where}:{number}: {target}: no such file")
                        continue
                    if anchor:
                        if not full.endswith(".md"):
                            problems.append(f"{where}:{number}: {target}: an anchor into a "
                                            "file that is not a page")
                            continue
                        if full not in anchor_cache:
                            anchor_cache[full] = anchors(full)
                        if anchor not in anchor_cache[full]:
                            problems.append(f"{where}:{number}: {target}: no heading "
                                            f"#{anchor} in {os.path.relpath(full, ROOT)}")
        self.assertEqual(problems, [], "\n" + "\n".join(problems))

    def test_no_page_points_outside_the_repository_for_the_rules(self):
        problems = []
        for page in pages():
            with open(page, encoding="utf-8") as f:
                problems += outside_citations(enumerate(f, 1), os.path.relpath(page, ROOT))
        self.assertEqual(problems, [], "\n" + "\n".join(problems))

    def test_no_file_outside_tests_points_outside_the_repository_for_the_rules(self):
        problems = []
        scanned = 0
        for path, text in repository_files():
            scanned += 1
            problems += outside_citations(enumerate(text.splitlines(), 1),
                                          os.path.relpath(path, ROOT))
        # The scan must have seen the source, or it proves nothing.
        self.assertGreater(scanned, 100, f"only {scanned} files under {ROOT}")
        self.assertEqual(problems, [], "\n" + "\n".join(problems))

    def test_the_scan_catches_a_citation(self):
        found = outside_citations([(1, "// see ../shared/SPEC.md, Rewards"),
                                   (2, "// SPEC's defaults"),
                                   (3, "# the paper, ../shared/paper/SVC-A2C.txt"),
                                   (4, "PYTHONPATH=../shared/vendor/gymnasium-1.3.0"),
                                   (5, "AF_UNSPEC; GENERATOR_UNSPECIFIED; docs/world.md")], "x")
        self.assertEqual([p.split(":")[1] for p in found], ["1", "2", "3"])


if __name__ == "__main__":
    unittest.main()
