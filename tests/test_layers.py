#!/usr/bin/env python3
"""test_layers.py -- the sources under src/ keep their layers and have no circles.

A unit is a source file with its header (x.c and x.h of one folder); a
header alone is a unit too.  Unit A depends on unit B when A includes B's
header or calls a function that B alone defines.  Two rules, as the
meson.build files state them:
  - no circle: the units of src/ depend on each other in one direction
    only (a circle means neither half can be read, tested or replaced
    without the other);
  - the layers: a folder of src/ uses only itself and the folders its
    meson.build names among its dependencies (core_dep, io_dep, ...), and
    what those name in turn.
Usage: test_layers.py [SRC] (default src, from the source root).  Prints
each fault with the files and names behind it; exits 1 on any.
"""
import os
import re
import sys

SRC = sys.argv[1] if len(sys.argv) > 1 else "src"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
# a function definition: at the start of a line, not static, a type, the
# name, and no ';' before the body (the project's style: the name and its
# parameters on the first line, or the parameters going on below)
DEFINITION = re.compile(r'^(?!static\b)(?!typedef\b)[A-Za-z_][\w \t\*]*?\b([a-z_]\w*)\s*\([^;{]*?\)\s*\{', re.M)
CALL = re.compile(r'\b([a-z_]\w*)\s*\(')


def strip(text):
    """The text without comments and string literals (a name in either is no call)."""
    text = re.sub(r'/\*.*?\*/', ' ', text, flags=re.S)
    text = re.sub(r'//[^\n]*', ' ', text)
    return re.sub(r'"(\\.|[^"\\\n])*"', '""', text)


def sources():
    """{path: text} of every .c and .h under SRC."""
    out = {}
    for root, _, names in os.walk(SRC):
        for n in names:
            if n.endswith((".c", ".h")):
                p = os.path.join(root, n)
                out[p] = open(p, encoding="utf-8", errors="replace").read()
    return out


def unit(path):
    return path[:-2]


def layers():
    """{folder: set of folders it may use}, from each src/*/meson.build."""
    dep_dir, uses = {}, {}
    for d in sorted(os.listdir(SRC)):
        mb = os.path.join(SRC, d, "meson.build")
        if not os.path.isfile(mb):
            continue
        text = strip(open(mb).read())
        for name in re.findall(r'^(\w+_dep)\s*=\s*declare_dependency', text, re.M):
            dep_dir[name] = d
        uses[d] = set(re.findall(r'\b(\w+_dep)\b', text))
    direct = {d: {dep_dir[n] for n in names if n in dep_dir and dep_dir[n] != d} for d, names in uses.items()}
    allowed = {}
    for d in direct:
        seen, todo = {d}, [d]
        while todo:
            for e in direct.get(todo.pop(), ()):
                if e not in seen:
                    seen.add(e)
                    todo.append(e)
        allowed[d] = seen
    return allowed


def circles(edges):
    """The strongly connected components of more than one unit (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main():
    files = sources()
    text = {p: strip(t) for p, t in files.items()}
    by_name = {}
    for p in files:
        by_name.setdefault(os.path.basename(p), []).append(p)
    definers = {}
    for p, t in text.items():
        if p.endswith(".c"):
            for name in DEFINITION.findall(t):
                definers.setdefault(name, set()).add(unit(p))
    edges, why = {}, {}

    def depend(a, b, reason):
        if a != b:
            edges.setdefault(a, set()).add(b)
            why.setdefault((a, b), []).append(reason)

    faults = []
    for p, t in sorted(text.items()):
        u = unit(p)
        edges.setdefault(u, set())
        for inc in INCLUDE.findall(files[p]):
            here = os.path.join(os.path.dirname(p), inc)
            found = [here] if here in files else by_name.get(os.path.basename(inc), [])
            if len(found) == 1:
                depend(u, unit(found[0]), "%s includes %s" % (p, inc))
        if p.endswith(".c"):
            for name in set(CALL.findall(t)):
                owners = definers.get(name, set())
                if len(owners) == 1:
                    depend(u, next(iter(owners)), "%s calls %s" % (p, name))
    allowed = layers()
    for (a, b), reasons in sorted(why.items()):
        da, db = a.split(os.sep)[1], b.split(os.sep)[1]
        if da in allowed and db not in allowed[da]:
            faults.append("layer: %s/ uses %s/, which its meson.build does not name: %s" %
                          (da, db, "; ".join(reasons[:3])))
    for comp in circles(edges):
        ties = ["%s -> %s (%s)" % (a, b, "; ".join(why[(a, b)][:3]))
                for a in comp for b in comp if (a, b) in why]
        faults.append("circle of %d units: %s\n    %s" % (len(comp), ", ".join(comp), "\n    ".join(ties)))
    units = len(edges)
    for f in faults:
        print("FAIL " + f)
    print("%s %d units, %d dependencies, %d folders: %d faults" %
          ("ok  " if not faults else "FAIL", units, sum(len(v) for v in edges.values()), len(allowed), len(faults)))
    return 1 if faults else 0


sys.exit(main())
