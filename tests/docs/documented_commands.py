#!/usr/bin/env python3
"""Runs every example command the documentation shows, so that none of them can rot.

  documented_commands.py --readme README.md ...      the commands in README.md's fenced code blocks
  documented_commands.py --help-of fhdrl_train ...   the examples in that app's --help

A command is a line of a fenced block (README) or an indented line of the --help text that starts
with `build/fhdrl_` or `fhdrl_`; a README line ending in a backslash continues on the next, and a
trailing `# comment` is dropped; in --help an example ends at a run of three spaces (the
explanation beside it). Each runs with the exact arguments shown, in a scratch copy of the
repository's layout (data/, weights/, configs/ and build/ linked from the real ones, ../shared/
from the shared maps' parent), so every relative path means what it means to a reader at the
repository root and every output lands in the scratch folder. A non-zero exit fails the test.

The few examples that are long runs by design are shortened, each by the rule in SHORTENED below
with its reason, and the test prints what it ran instead.
"""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

# (pattern the documented command matches, what to change, why), applied with re.sub to the
# command's text.
SHORTENED = [
    (r"--maps \S*aws_small_house\.yaml\S*", "--maps ../shared/maps/tb3_world.yaml",
     "README's 16-trial run over eight shared maps takes ~3 min: only its quickest map, tb3_world (2 trials)"),
    (r"^(build/fhdrl_train --config configs/td3\.yaml .*)$", r"\1 --steps 300",
     "a full training run is 300 000 steps (~25 min): 300 steps exercise the same outputs"),
]
# Placeholders the --help texts use for "your file".
PLACEHOLDERS = {"W": "weights/td3_actor.safetensors"}


def readme_commands(path):
    commands, in_block, pending = [], False, ""
    with open(path, encoding="utf-8") as f:
        for line in f:
            stripped = line.strip()
            if stripped.startswith("```"):
                in_block, pending = not in_block, ""
                continue
            if not in_block:
                continue
            text = pending + stripped
            if text.endswith("\\"):
                pending = text[:-1].rstrip() + " "
                continue
            pending = ""
            text = re.sub(r"\s+#.*$", "", text)
            if re.match(r"^(build/)?fhdrl_\w+(\s|$)", text):
                commands.append(text)
    return commands


def help_commands(binary, app):
    out = subprocess.run([binary, "--help"], capture_output=True, text=True, check=True).stdout
    commands = []
    for line in out.splitlines():
        m = re.match(r"^\s+(" + re.escape(app) + r"(\s.*)?)$", line)
        if not m:
            continue
        command = re.split(r"\s{3,}", m.group(1).rstrip(")").strip())[0].rstrip(")")
        words = [PLACEHOLDERS.get(w, w) for w in command.split()]
        commands.append(" ".join(words))
    return commands


def prepared(command, used):
    if command.startswith("fhdrl_"):
        command = "build/" + command
    for i, (pattern, replacement, _) in enumerate(SHORTENED):
        new = re.sub(pattern, replacement, command)
        if new != command:
            used.add(i)
            command = new
    return command


def scratch_tree(root, source_dir, build_dir, shared_dir):
    repo = os.path.join(root, "repo")
    os.makedirs(repo)
    for name in ("data", "weights", "configs"):
        os.symlink(os.path.join(source_dir, name), os.path.join(repo, name))
    os.symlink(build_dir, os.path.join(repo, "build"))
    if shared_dir and os.path.isdir(shared_dir):
        os.symlink(shared_dir, os.path.join(root, "shared"))
    return repo


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--readme")
    parser.add_argument("--help-of")
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--shared-dir", default="")
    args = parser.parse_args()

    if args.readme:
        commands = readme_commands(args.readme)
    else:
        commands = help_commands(os.path.join(args.build_dir, args.help_of), args.help_of)
    if not commands:
        print("no example commands found", file=sys.stderr)
        return 1

    failures, used = 0, set()
    with tempfile.TemporaryDirectory(prefix="fhdrl_documented_") as root:
        repo = scratch_tree(root, os.path.abspath(args.source_dir), os.path.abspath(args.build_dir),
                            os.path.abspath(args.shared_dir) if args.shared_dir else "")
        for documented in commands:
            command = prepared(documented, used)
            if "../shared/" in command and not os.path.isdir(os.path.join(root, "shared")):
                print(f"SKIP (no shared maps at {args.shared_dir}): {documented}")
                continue
            same = command == documented or command == "build/" + documented
            shown = documented if same else f"{documented}\n    ran as: {command}"
            start = time.monotonic()
            run = subprocess.run(shlex.split(command), cwd=repo, capture_output=True, text=True,
                                 env=dict(os.environ, FHDRL_DATA_DIR=os.path.join(repo, "data")))
            took = time.monotonic() - start
            if run.returncode != 0:
                failures += 1
                print(f"FAIL (exit {run.returncode}, {took:.1f} s): {shown}\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
            else:
                print(f"ok ({took:.1f} s): {shown}")
    for i in sorted(used):
        print(f"shortened: {SHORTENED[i][2]}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
