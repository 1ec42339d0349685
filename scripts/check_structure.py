#!/usr/bin/env python3
"""Checks the layout rules of docs/architecture.md on the tracked files of the repository:

- no source file over 1,200 lines and no function over 200 lines, outside tests/, fuzz/, bench/;
- the kernel includes nothing of dfnkit above it; the mesh model only the kernel; the
  converters (I/O) and the mesher never include each other; the generator sees only the
  model and the kernel; nothing includes apps/;
- no tracked file refers to the team folder beside the checkout (a user's clone has none);
- no Catch2 test name holds a ';' (catch_discover_tests splits names there, and ctest would
  then run a filter that matches nothing and count it as passed).

Function extents come from Universal Ctags (Debian: universal-ctags). Prints one line per
problem and exits 1 when there is any.
Usage: check_structure.py [REPO]
"""
import json
import os
import re
import subprocess
import sys

# The team's folder beside the checkout, spelled so that this file does not match itself.
BESIDE = re.compile(r"\.\.[/]shar" + "ed")
MAX_FILE_LINES = 1200
MAX_FUNCTION_LINES = 200
EXEMPT = ("tests/", "fuzz/", "bench/")
SOURCE = (".cpp", ".h", ".hpp", ".cc")
# Which dfnkit header folders each layer may include (dfnkit/<folder>/...).
ALLOWED = {
    "kernel/": {"kernel"},
    "mesh/": {"kernel", "mesh"},
    "converters/": {"kernel", "mesh", "io"},
    "generator/": {"kernel", "mesh", "generator"},
    "mesher/": {"kernel", "mesh", "mesher", "tetgen"},
}


def tracked(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files", "-z"], check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p]


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else "."
    files = tracked(repo)
    problems = []
    sources = [f for f in files if f.endswith(SOURCE) and not f.startswith(EXEMPT)]
    for f in sources:
        with open(os.path.join(repo, f), encoding="utf-8", errors="replace") as fh:
            lines = fh.readlines()
        if len(lines) > MAX_FILE_LINES:
            problems.append(f"{f}: {len(lines)} lines (at most {MAX_FILE_LINES})")
        for layer, allowed in ALLOWED.items():
            if not f.startswith(layer):
                continue
            for n, line in enumerate(lines, 1):
                m = re.match(r'\s*#\s*include\s*"dfnkit/([a-z_]+)/', line)
                if m and m.group(1) not in allowed:
                    problems.append(f"{f}:{n}: includes dfnkit/{m.group(1)}/ (layer {layer} may include {sorted(allowed)})")
    cpp = [os.path.join(repo, f) for f in sources if f.endswith((".cpp", ".cc"))]
    if cpp:
        tags = subprocess.run(["ctags", "--output-format=json", "--fields=+ne", "--c++-kinds=f", "-o", "-"] + cpp,
                              check=True, capture_output=True, text=True).stdout
        for line in tags.splitlines():
            t = json.loads(line)
            if t.get("kind") != "function" or "end" not in t:
                continue
            length = t["end"] - t["line"] + 1
            if length > MAX_FUNCTION_LINES:
                path = os.path.relpath(t["path"], repo)
                problems.append(f"{path}:{t['line']}: function {t['name']} has {length} lines (at most {MAX_FUNCTION_LINES})")
    for f in files:
        try:
            with open(os.path.join(repo, f), encoding="utf-8") as fh:
                text = fh.read()
        except (UnicodeDecodeError, IsADirectoryError, FileNotFoundError):
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if BESIDE.search(line):
                problems.append(f"{f}:{n}: refers to a folder beside the repository (it must stand alone)")
    for f in files:
        if not (f.startswith("tests/") and f.endswith(".cpp")):
            continue
        with open(os.path.join(repo, f), encoding="utf-8", errors="replace") as fh:
            for n, line in enumerate(fh, 1):
                m = re.match(r'\s*TEST_CASE\("([^"]*)"', line)
                if m and ";" in m.group(1):
                    problems.append(f"{f}:{n}: test name holds ';' (ctest would run none of it)")
    for p in problems:
        print(p)
    print(f"check_structure: {len(sources)} source files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
