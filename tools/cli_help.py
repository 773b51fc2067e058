#!/usr/bin/env python3
"""cli_help.py -- keeps the --help texts in docs/cli.md the program's own.

  tools/cli_help.py CABLAB --check   exit 1, naming each command whose
                                     --help differs from docs/cli.md
  tools/cli_help.py CABLAB --write   put every command's current --help
                                     into docs/cli.md (a new command gets
                                     its own section before "Exit statuses")

In docs/cli.md, `cablab --help` is the fenced block that starts with
"$ cablab --help", and each command's help is the first fenced block under
its "### cablab COMMAND" heading.
"""
import re
import subprocess
import sys

DOC = "docs/cli.md"


def help_of(cablab, *args):
    out = subprocess.run([cablab, *args, "--help"], capture_output=True, text=True, check=True)
    return out.stdout.rstrip("\n")


def commands(top):
    """The command names `cablab --help` lists."""
    names, on = [], False
    for line in top.splitlines():
        if line.startswith("commands:"):
            on = True
        elif on and re.match(r"^  [a-z]", line):
            names.append(line.split()[0])
        elif on and not line.strip():
            break
    return names


def block_after(text, heading):
    """(start, end) of the text inside the first fenced block after heading."""
    h = text.find(heading)
    if h < 0:
        return None
    a = text.find("```\n", h)
    b = text.find("\n```", a + 4)
    return (a + 4, b) if a >= 0 and b >= 0 else None


def main():
    cablab, mode = sys.argv[1], sys.argv[2]
    text = open(DOC, encoding="utf-8").read()
    top = help_of(cablab)
    wanted = [("top", "$ cablab --help\n" + top, "```\n$ cablab --help")]
    wanted += [(c, help_of(cablab, c), "### cablab %s\n" % c) for c in commands(top)]
    bad = []
    for name, want, heading in wanted:
        if name == "top":
            a = text.find(heading)
            span = (a + 4, text.find("\n```", a + 4)) if a >= 0 else None
        else:
            span = block_after(text, heading)
        if span and text[span[0]:span[1]] == want:
            continue
        bad.append(name)
        if mode != "--write":
            continue
        if span:
            text = text[:span[0]] + want + text[span[1]:]
        else:
            at = text.find("## Exit statuses")
            text = text[:at] + "### cablab %s\n\n```\n%s\n```\n\n" % (name, want) + text[at:]
    if mode == "--write":
        open(DOC, "w", encoding="utf-8").write(text)
        print("cli_help: updated %s" % (", ".join(bad) if bad else "nothing"))
        return 0
    for name in bad:
        print("FAIL: docs/cli.md does not hold the current --help of %s" % ("cablab" if name == "top" else "cablab " + name))
    if not bad:
        print("ok: docs/cli.md holds the --help of cablab and of its %d commands" % (len(wanted) - 1))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
