"""The include graph of the sources: the folders depend one way, and no two files depend on each
other (a file is its .h and its .cc together, so a .cc that includes a header whose own file
includes the first file's header is a loop, even when no header includes itself).

    include_graph.py SOURCE_DIR
    include_graph.py --self-test    (a scratch tree with each kind of problem)

Exit 1 with each offending include (file, line, target) or each loop (its files in order).
"""

import os
import re
import sys
import tempfile

# What each folder may include besides itself; a generated header (oilc_version.h) and the
# system's are not folders and are not checked. The chain model <- analysis <- io <- sweeps <-
# reports <- cli; humanoid/ is a plant beside analysis (model only); bench/ measures the layers
# below reports; python/ and include/ are front ends of the library modules; cli/ and tests/ may
# use everything but python/.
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
    "tests": {"model", "analysis", "io", "sweeps", "humanoid", "reports", "bench", "cli"},
}
SOURCES = (".h", ".hpp", ".cc", ".cpp")
INCLUDE = re.compile(r'\s*#\s*include\s*([<"])([^">]+)[">]')


def include_lines(path):
    """(line number, text) of a file with its /* */ comments blanked."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return enumerate(text.split("\n"), 1)


def read_graph(root):
    """Edges between files (path without extension), where each include was written, and the
    includes written in a way that hides their file (angle brackets, a path from the including
    file's own folder, '..')."""
    edges, where, style = {}, {}, []
    for folder in ALLOWED:
        for directory, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if not name.endswith(SOURCES):
                    continue
                path = os.path.relpath(os.path.join(directory, name), root)
                unit = os.path.splitext(path)[0]
                edges.setdefault(unit, set())
                for number, line in include_lines(os.path.join(root, path)):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    bracket, written = m.groups()
                    at = f"{path}:{number}"
                    beside = os.path.normpath(os.path.join(os.path.dirname(path), written))
                    from_root = os.path.normpath(written)
                    if ".." in written.split("/"):
                        style.append(f"{at}: {written} is written with '..': write it from the source root")
                        target = beside
                    elif bracket == '"' and beside != from_root and os.path.isfile(os.path.join(root, beside)):
                        style.append(f"{at}: {written} is written from the file's own folder: write {beside}")
                        target = beside
                    elif os.path.isfile(os.path.join(root, from_root)):
                        if bracket == "<":
                            style.append(f"{at}: <{written}> is a header of this tree: write it in quotes")
                        target = from_root
                    else:
                        continue  # a system or generated header
                    target = os.path.splitext(target)[0]
                    if target != unit:
                        edges[unit].add(target)
                        where.setdefault((unit, target), at)
    return edges, where, style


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
    edges, where, style = read_graph(root)
    problems = style + folder_violations(edges, where)
    for component in loops(edges):
        inside = set(component)
        links = [where[(a, b)] + f" ({a} -> {b})" for a in component for b in sorted(edges[a]) if b in inside]
        problems.append("files that include each other: " + ", ".join(component) + "\n    " + "\n    ".join(links))
    return problems, edges


def self_test():
    """The checks can fail: loops through a .cc and across folders, upward includes in quotes and in
    angle brackets, an include from the file's own folder and one with '..', and an include in a
    comment that is not one."""
    files = {
        "model/a.h": '#include "model/b.h"\n',
        "model/b.h": "",
        "model/b.cc": '#include "model/b.h"\n#include "model/a.h"\n',  # b -> a -> b
        "model/c.h": '#include "sweeps/d.h"\n',  # model/ above sweeps/, and a loop with d
        "sweeps/d.h": '#include "model/c.h"\n#include <vector>\n',
        "model/f.hpp": "#include <reports/g.h>\n",  # upward, in angle brackets
        "reports/g.h": "",
        "analysis/e.h": '#include "e2.h"\n#include "../model/b.h"\n',  # own folder; '..'
        "analysis/e2.h": "",
        "io/k.cc": '/* #include "reports/g.h" */\n#include "analysis/e.h"\n',  # a comment is no include
    }
    expected = [
        "files that include each other: model/a, model/b",
        "model/c.h:1: model/ includes sweeps/d.h, against the folder order",
        "files that include each other: model/c, sweeps/d",
        "model/f.hpp:1: <reports/g.h> is a header of this tree",
        "model/f.hpp:1: model/ includes reports/g.h, against the folder order",
        "analysis/e.h:1: e2.h is written from the file's own folder",
        "analysis/e.h:2: ../model/b.h is written with '..'",
    ]
    with tempfile.TemporaryDirectory() as root:
        for name, text in files.items():
            os.makedirs(os.path.join(root, os.path.dirname(name)), exist_ok=True)
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        problems, _ = problems_of(root)
    text = "\n".join(problems)
    missing = [e for e in expected if e not in text]
    if missing or len(problems) != len(expected):
        print("self-test: missing", missing, "got:\n" + text)
        return 1
    print(f"include_graph self-test: the {len(expected)} planted problems are reported, nothing else")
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
