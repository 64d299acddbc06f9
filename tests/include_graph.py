"""The include graph of the sources: the folders depend one way, and no two files depend on each
other (a file is its .h and its .cc together, so a .cc that includes a header whose own file
includes the first file's header is a loop, even when no header includes itself).

    include_graph.py SOURCE_DIR
    include_graph.py --self-test    (a scratch tree with one loop and one upward include)

Exit 1 with each offending include (file, line, target) or each loop (its files in order).
"""

import os
import re
import sys
import tempfile

# What each folder may include besides itself; a generated header (oilc_version.h) and the
# system's are not folders and are not checked. The chain model <- analysis <- io <- sweeps <-
# reports <- cli; humanoid/ is a plant beside analysis (model only); bench/ measures the layers
# below reports; python/ and include/ are front ends like cli/.
ALLOWED = {
    "model": set(),
    "analysis": {"model"},
    "io": {"model", "analysis"},
    "sweeps": {"model", "analysis", "io"},
    "humanoid": {"model"},
    "reports": {"model", "analysis", "io", "sweeps"},
    "bench": {"model", "analysis", "io", "sweeps", "humanoid"},
    "cli": {"model", "analysis", "io", "sweeps", "humanoid", "reports", "bench"},
    "python": {"model", "analysis", "io", "sweeps", "reports"},
    "include": {"model", "analysis", "io", "sweeps", "reports"},
}
INCLUDE = re.compile(r'\s*#\s*include\s+"([^"]+)"')


def read_graph(root):
    """Edges between files (path without extension) and where each include was written."""
    edges, where = {}, {}
    for folder in ALLOWED:
        for directory, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.relpath(os.path.join(directory, name), root)
                unit = os.path.splitext(path)[0]
                edges.setdefault(unit, set())
                with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = os.path.splitext(m.group(1))[0]
                        if target != unit:
                            edges[unit].add(target)
                            where.setdefault((unit, target), f"{path}:{number}")
    return edges, where


def folder_violations(edges, where):
    out = []
    for unit, targets in sorted(edges.items()):
        folder = unit.split("/")[0]
        for target in sorted(targets):
            other = target.split("/")[0]
            if "/" not in target or other == folder or other not in ALLOWED:
                continue
            if other not in ALLOWED[folder]:
                out.append(f"{where[(unit, target)]}: {folder}/ includes {target}.h, against the folder order")
    return out


def loops(edges):
    """Strongly connected components of more than one file (Tarjan, iterative)."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []
    counter = 0
    for start in sorted(edges):
        if start in index:
            continue
        work = [(start, iter(sorted(edges.get(start, ()))))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in edges:
                    continue  # a header outside the checked folders
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(edges.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def problems_of(root):
    edges, where = read_graph(root)
    problems = folder_violations(edges, where)
    for component in loops(edges):
        inside = set(component)
        links = [where[(a, b)] + f" ({a} -> {b})" for a in component for b in sorted(edges[a]) if b in inside]
        problems.append("files that include each other: " + ", ".join(component) + "\n    " + "\n    ".join(links))
    return problems, edges


def self_test():
    """The checks can fail: a loop through a .cc and an include against the folder order."""
    files = {
        "model/a.h": '#include "model/b.h"\n',
        "model/b.h": "",
        "model/b.cc": '#include "model/b.h"\n#include "model/a.h"\n',  # b -> a -> b
        "model/c.h": '#include "sweeps/d.h"\n',  # model/ above sweeps/
        "sweeps/d.h": '#include "model/c.h"\n',
        "analysis/e.h": '#include "model/c.h"\n#include <vector>\n',
    }
    with tempfile.TemporaryDirectory() as root:
        for name, text in files.items():
            os.makedirs(os.path.join(root, os.path.dirname(name)), exist_ok=True)
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        problems, _ = problems_of(root)
    text = "\n".join(problems)
    expected = ["model/a, model/b", "model/c.h:1: model/ includes sweeps/d.h", "model/c, sweeps/d"]
    missing = [e for e in expected if e not in text]
    if missing or len(problems) != 3:
        print("self-test: expected", expected, "got:\n" + text)
        return 1
    print("include_graph self-test: the loops and the upward include are reported")
    return 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = sys.argv[1]
    problems, edges = problems_of(root)
    if len(edges) < 50:
        problems.append(f"only {len(edges)} files found under {root}: the wrong folder?")
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"include_graph: {len(edges)} files, {sum(len(t) for t in edges.values())} includes, no loop, folder order kept")
    return 0


if __name__ == "__main__":
    sys.exit(main())
