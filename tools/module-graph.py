#!/usr/bin/env python3
"""Circular imports between the modules of each crate.

For every crate under crates/*/src it maps each file to its module path
(lib.rs/main.rs: the root; a.rs or a/mod.rs: `a`; a/b.rs: `a::b`), collects
the module paths each file names (`use crate::…`, `use super::…`,
`use self::…` and inline `crate::…` / `super::…` paths, braces expanded),
resolves each to the deepest module that exists, and then, for every parent
module, projects the edges onto its children: child A depends on sibling B
when some file inside A names something inside B. A circle is a strongly
connected component of two or more siblings. Only source files count
(`#[cfg(test)]` blocks are not told apart; a test-only import that closes a
circle is reported too).

Usage: tools/module-graph.py [--all] [CRATE_DIR ...]
  (default: every crates/*/ of the repository; --all also prints every
  sibling edge, not only the circles). Exit status 1 when a circle exists.
"""

import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def module_of(src, path):
    rel = os.path.relpath(path, src)[: -len(".rs")].split(os.sep)
    if rel in (["lib"], ["main"]):
        return ()
    if rel[-1] == "mod":
        rel = rel[:-1]
    return tuple(rel)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    # String literals (so a message naming `crate::x` is not an import).
    return re.sub(r'"(\\.|[^"\\])*"', '""', text)


def expand_use(tree):
    """`a::{b, c::{d, e}}` → [a::b, a::c::d, a::c::e] (as lists of segments)."""
    tree = re.sub(r"\s+", "", tree)
    out = []

    def walk(prefix, t):
        if "{" not in t:
            for part in filter(None, t.split(",")):
                segs = [s for s in part.split(" as ")[0].split("::") if s]
                out.append(prefix + segs)
            return
        i = t.index("{")
        head = [s for s in t[:i].split("::") if s]
        depth, start, parts = 0, i + 1, []
        for j in range(i, len(t)):
            if t[j] == "{":
                depth += 1
            elif t[j] == "}":
                depth -= 1
                if depth == 0:
                    parts.append(t[start:j])
                    rest = t[j + 1 :].lstrip(",")
                    break
            elif t[j] == "," and depth == 1:
                parts.append(t[start:j])
                start = j + 1
        for p in parts:
            walk(prefix + head, p)
        if rest:
            walk(prefix, rest)

    walk([], tree)
    return out


def references(text):
    """Every path that starts with crate/super/self, as segment lists."""
    text = strip_comments(text)
    refs = []
    for m in re.finditer(r"\buse\s+([^;]+);", text):
        refs.extend(expand_use(m.group(1)))
    body = re.sub(r"\buse\s+[^;]+;", "", text)
    for m in re.finditer(r"\b((?:crate|super|self)(?:::\w+)+)", body):
        refs.append(m.group(1).split("::"))
    return [r for r in refs if r and r[0] in ("crate", "super", "self")]


def resolve(here, segs, modules):
    """The deepest existing module a path names, from the file's module `here`."""
    if segs[0] == "crate":
        base, rest = (), segs[1:]
    else:
        # Inside a.rs or a/mod.rs, `self` is `a` and `super` is a's parent.
        base = here
        rest = list(segs)
        while rest and rest[0] in ("self", "super"):
            if rest[0] == "super":
                base = base[:-1]
            rest = rest[1:]
    path = base
    for s in rest:
        if path + (s,) in modules:
            path = path + (s,)
        else:
            break
    return path


def circles(edges):
    """Strongly connected components (size ≥ 2) of a dict graph, Tarjan."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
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

    nodes = set(edges) | {w for ws in edges.values() for w in ws}
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def name(m):
    return "::".join(m) if m else "(root)"


def crate_report(crate_dir, show_all):
    src = os.path.join(crate_dir, "src")
    files = []
    for d, _, fs in os.walk(src):
        files += [os.path.join(d, f) for f in fs if f.endswith(".rs")]
    mods = {module_of(src, f): f for f in files}
    modules = set(mods)
    # Every ancestor of a module is a module too.
    for m in list(modules):
        for k in range(len(m)):
            modules.add(m[:k])
    file_edges = set()
    for m, f in mods.items():
        for segs in references(open(f, encoding="utf-8").read()):
            t = resolve(m, segs, modules)
            if t != m:
                file_edges.add((m, t))
    found = []
    parents = sorted({m[:k] for m in modules for k in range(len(m))})
    for p in parents:
        sib = {}
        for a, b in file_edges:
            if len(a) > len(p) and len(b) > len(p) and a[: len(p)] == p and b[: len(p)] == p:
                ca, cb = a[: len(p) + 1], b[: len(p) + 1]
                if ca != cb:
                    sib.setdefault(ca, set()).add(cb)
        if show_all:
            for a in sorted(sib):
                print(f"  {name(a)} -> {', '.join(name(b) for b in sorted(sib[a]))}")
        for comp in circles(sib):
            found.append((p, comp, sib))
    label = os.path.relpath(crate_dir, ROOT)
    if not found:
        print(f"{label}: no module circles ({len(mods)} files)")
    for p, comp, sib in found:
        members = set(comp)
        detail = "; ".join(
            f"{name(a)} -> {name(b)}" for a in comp for b in sorted(sib.get(a, ())) if b in members
        )
        print(f"{label}: circle under {name(p)}: {' <-> '.join(name(c) for c in comp)}  [{detail}]")
    return len(found)


def main():
    args = sys.argv[1:]
    show_all = "--all" in args
    dirs = [a for a in args if a != "--all"]
    if not dirs:
        base = os.path.join(ROOT, "crates")
        dirs = sorted(os.path.join(base, d) for d in os.listdir(base) if os.path.isdir(os.path.join(base, d, "src")))
    n = sum(crate_report(d, show_all) for d in dirs)
    sys.exit(1 if n else 0)


if __name__ == "__main__":
    main()
