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

--check also holds the man page, docs/cablab.1, against the program: its
COMMANDS section has an entry for each command of `cablab --help` and for
nothing else, and it names every long option of `cablab run --help` (the
command most of its readers come for).
"""
import re
import subprocess
import sys

DOC = "docs/cli.md"
MAN = "docs/cablab.1"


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


def man_problems(cablab, top):
    """What docs/cablab.1 misses or has too many, as lines to print."""
    man = open(MAN, encoding="utf-8").read()
    section = re.search(r"^\.SH COMMANDS\n(.*?)^\.SH ", man, re.S | re.M).group(1)
    # an entry is the line after .TP: ".BI run \" SCENARIO\"", ".B modes"
    entries = re.findall(r"^\.TP\n\.B[IR]? +([a-z]+)", section, re.M)
    listed = commands(top)
    out = ["FAIL: %s has no entry for the command %s" % (MAN, c) for c in listed if c not in entries]
    out += ["FAIL: %s has an entry for %s, which is no command" % (MAN, c) for c in entries if c not in listed]
    flat = man.replace("\\-", "-")
    opts = sorted(set(re.findall(r"--[a-z][a-z-]*", help_of(cablab, "run"))))
    out += ["FAIL: %s does not name run's option %s" % (MAN, o) for o in opts if o not in flat]
    return out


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
    man = man_problems(cablab, top)
    print("\n".join(man) if man else "ok: %s has every command and every option of run" % MAN)
    return 1 if bad or man else 0


if __name__ == "__main__":
    sys.exit(main())
