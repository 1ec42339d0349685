#!/usr/bin/env python3
"""Runs every dfnconvert example of README.md, docs/*.md and `dfnconvert [SUB] --help` as
written, from the repository root, and fails when one exits non-zero.

An example is a command line in a ```sh block (backslash continuations joined) whose first
word is `dfnconvert` or a path ending in /dfnconvert, or a line of a --help text's
"Examples:" section. Other lines of ```sh blocks (builds, benchmarks, scripts) are not run;
blocks fenced as ``` or ```text (synopses with [optional] parts) are not run either.

The commands run in a scratch folder that mirrors the repository root (a symbolic link per
top-level entry, so that examples/, tests/data/ and docs/ resolve as in the repository, and
outputs land in the scratch folder), with `dfnconvert` and
build/release/apps/dfnconvert/dfnconvert both the binary of BUILD, in file order, so that an
example may read what an earlier one of the same file wrote.

Usage: doc_examples.py BUILD [SCRATCH]     (BUILD: a build tree, e.g. build/ci)
"""
import os
import re
import shutil
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = ["README.md"] + sorted("docs/" + f for f in os.listdir(os.path.join(REPO, "docs")) if f.endswith(".md"))
COMMAND = re.compile(r"^(\S*/)?dfnconvert(\s|$)")


def sh_blocks(text):
    """The command lines of the ```sh blocks, continuations joined."""
    lines, inside, pending = [], False, ""
    for raw in text.splitlines():
        if raw.startswith("```"):
            inside = raw.strip() in ("```sh", "```bash", "```shell")
            pending = ""
            continue
        if not inside:
            continue
        line = pending + raw.strip()
        if line.endswith("\\"):
            pending = line[:-1] + " "
            continue
        pending = ""
        lines.append(line)
    return lines


def help_examples(binary):
    """The example lines of the --help of dfnconvert and of each subcommand."""
    out = subprocess.run([binary, "--help"], capture_output=True, text=True).stdout
    parts = re.split(r"^subcommands:", out, flags=re.M | re.I)
    subs = re.findall(r"^\s{2}(\w+)\s{2,}", parts[1].split("\n\n")[0], re.M) if len(parts) > 1 else []
    found = []
    for args in [[]] + [[s] for s in subs]:
        text = subprocess.run([binary] + args + ["--help"], capture_output=True, text=True).stdout
        in_examples = False
        for line in text.splitlines():
            if re.match(r"^Examples?:", line):
                in_examples = True
                continue
            if in_examples and line.startswith("  dfnconvert "):
                found.append((" ".join(["dfnconvert"] + args + ["--help"]), line.strip()))
            elif in_examples and line.strip() and not line.startswith("  "):
                in_examples = False
    return found, subs


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    build = os.path.abspath(sys.argv[1])
    scratch = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(build, "doc_examples"))
    binary = os.path.join(build, "apps", "dfnconvert", "dfnconvert")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(os.path.join(scratch, "build", "release", "apps", "dfnconvert"))
    os.makedirs(os.path.join(scratch, ".bin"))
    for entry in os.listdir(REPO):
        if entry not in ("build", ".git"):
            os.symlink(os.path.join(REPO, entry), os.path.join(scratch, entry))
    os.symlink(binary, os.path.join(scratch, "build", "release", "apps", "dfnconvert", "dfnconvert"))
    os.symlink(binary, os.path.join(scratch, ".bin", "dfnconvert"))
    env = dict(os.environ, PATH=os.path.join(scratch, ".bin") + os.pathsep + os.environ.get("PATH", ""))

    examples = []
    for doc in DOCS:
        with open(os.path.join(REPO, doc), encoding="utf-8") as f:
            examples += [(doc, line) for line in sh_blocks(f.read()) if COMMAND.match(line)]
    from_help, subs = help_examples(binary)
    examples += from_help
    failures = 0
    for where, line in examples:
        r = subprocess.run(["bash", "-c", line], cwd=scratch, env=env, capture_output=True, text=True)
        status = "ok" if r.returncode == 0 else f"FAILED (exit {r.returncode})"
        print(f"{where}: {line}: {status}")
        if r.returncode != 0:
            failures += 1
            print("  " + (r.stdout + r.stderr).strip().replace("\n", "\n  "))
    helpless = [s for s in subs if not any(w == f"dfnconvert {s} --help" for w, _ in from_help)]
    for s in helpless:
        print(f"dfnconvert {s} --help: no example")
    print(f"{len(examples)} examples, {failures} failed; {len(helpless)} subcommands without an example")
    sys.exit(1 if failures or helpless or not examples else 0)


if __name__ == "__main__":
    main()
