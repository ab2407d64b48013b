#!/usr/bin/env python3
"""The include graph has no arrow back up.

Reads every `#include "..."` of the C++ files under src/, camera/ and tests/ and checks two
graphs:
  - inside each folder, the graph of its files (a header and its .cc are one node, `x.h` +
    `x.cc` = `x`) must be acyclic: its files then fall into layers, and a lower file never
    includes a higher one;
  - the graph of the folders themselves (src/core, camera/vision, ...) must be acyclic too.
Exit 0 with each folder's layers printed; exit 1 naming every cycle and the include lines that
make it. Before checking the project, the checker is run on two small trees written to a
temporary folder, one with a cycle and one without, so that it is known to find one.

Usage: include_graph_test.py [SOURCE_ROOT]   (default: the repository holding this file)
"""

import pathlib
import re
import sys
import tempfile

# Where the project's quoted includes are resolved from after the including file's own folder
# ("core/x.h" is src/core/x.h, "camera/x.h" is camera/x.h, "support/x.h" is tests/support/x.h),
# and the folders whose files are checked.
INCLUDE_ROOTS = ("src", ".", "tests")
SCANNED = ("src", "camera", "tests")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def read_edges(root):
    """{node: {included node: [(file, line number), ...]}}; a node is 'folder/stem'."""
    edges = {}
    for top in SCANNED:
        for path in sorted((root / top).rglob("*")):
            if path.suffix not in (".h", ".cc"):
                continue
            node = node_of(path.relative_to(root))
            out = edges.setdefault(node, {})
            for number, text in enumerate(path.read_text().splitlines(), 1):
                match = INCLUDE.match(text)
                target = match and resolve(root, path.parent, match.group(1))
                if target and target != node:
                    out.setdefault(target, []).append((path.relative_to(root), number))
    return edges


def node_of(relative):
    return (relative.parent / relative.stem).as_posix()


def resolve(root, folder, name):
    """The node a quoted include names, or None when it is not a project file."""
    for base in (folder, *(root / r for r in INCLUDE_ROOTS)):
        candidate = base / name
        if candidate.is_file():
            return node_of(candidate.relative_to(root))
    return None


def folder_of(node):
    return node.rsplit("/", 1)[0]


def cycles(graph):
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def shortest_cycle(graph, component):
    """The shortest path from the component's first node back to it: [v, ..., v]."""
    start = component[0]
    parent, frontier = {}, [start]
    while frontier:
        following = []
        for v in frontier:
            for w in sorted(graph[v] & set(component)):
                if w == start:
                    path = [v]
                    while path[-1] != start:
                        path.append(parent[path[-1]])
                    return [start] + path[::-1][1:] + [start] if len(path) > 1 else [start, start]
                if w not in parent:
                    parent[w] = v
                    following.append(w)
        frontier = following
    return [start]


def layers(graph, nodes):
    """Each node's layer in an acyclic graph: 0 includes nothing of `nodes`, else 1 + the
    highest layer it includes."""
    layer = {}

    def of(v):
        if v not in layer:
            below = [of(w) for w in graph.get(v, ()) if w in nodes]
            layer[v] = 1 + max(below) if below else 0
        return layer[v]

    for v in nodes:
        of(v)
    return layer


def check(root, report=print):
    """Reports the layers or the cycles of both graphs; returns the number of cycles."""
    edges = read_edges(root)
    folders = {}
    for node in edges:
        folders.setdefault(folder_of(node), set()).add(node)
    failures = 0
    for folder in sorted(folders):
        nodes = folders[folder]
        inside = {v: {w for w in edges[v] if w in nodes} for v in nodes}
        found = cycles(inside)
        for component in found:
            loop = shortest_cycle(inside, component)
            report(f"FAIL {folder}: an arrow back up, {' -> '.join(loop)}"
                   f" (of a cycle between {len(component)} files):")
            for v, w in zip(loop, loop[1:]):
                for path, number in edges[v][w]:
                    report(f"  {path}:{number} includes {w}")
        failures += len(found)
        if not found:
            layer = layers(inside, nodes)
            report(f"ok   {folder}: {len(nodes)} files in {1 + max(layer.values())} layers")
    failures += check_folders(edges, report)
    return failures


def check_folders(edges, report):
    """The folder graph: a cycle between folders is reported with one include per arrow."""
    graph, example = {}, {}
    for v, out in edges.items():
        for w, lines in out.items():
            a, b = folder_of(v), folder_of(w)
            if a != b:
                graph.setdefault(a, set()).add(b)
                example.setdefault((a, b), lines[0])
    found = cycles(graph)
    for component in found:
        report(f"FAIL folders: a cycle between {', '.join(component)}:")
        for a in component:
            for b in sorted(graph.get(a, set()) & set(component)):
                path, number = example[(a, b)]
                report(f"  {a} -> {b} ({path}:{number})")
    if not found:
        nodes = set(graph) | {b for out in graph.values() for b in out}
        layer = layers(graph, nodes)
        order = sorted(nodes, key=lambda f: (layer[f], f))
        report(f"ok   folders: {len(nodes)} folders, lowest first: {' < '.join(order)}")
    return len(found)


def write_tree(root, files):
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def self_test():
    """The checker finds a cycle inside a folder and one between folders, and passes a tree
    without; returns a list of what went wrong."""
    acyclic = {
        "src/core/a.h": "",
        "src/core/b.h": '#include "core/a.h"\n',
        "src/core/b.cc": '#include "core/b.h"\n',
        "camera/c.h": '#include "core/b.h"\n',
    }
    back_up = dict(acyclic, **{"src/core/a.cc": '#include "core/a.h"\n#include "core/b.h"\n'})
    folders = dict(acyclic, **{"src/core/d.h": '#include "camera/c.h"\n'})
    problems = []
    for name, files, expected in (("acyclic", acyclic, 0), ("back_up", back_up, 1),
                                  ("folders", folders, 1)):
        with tempfile.TemporaryDirectory() as tmp:
            write_tree(pathlib.Path(tmp), files)
            lines = []
            found = check(pathlib.Path(tmp), lines.append)
            if found != expected:
                problems.append(f"self-test '{name}': {found} cycles, expected {expected}: "
                                + "; ".join(lines))
    return problems


def main():
    problems = self_test()
    for p in problems:
        print(f"FAIL {p}")
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1])
    failures = check(root.resolve())
    return 1 if problems or failures else 0


if __name__ == "__main__":
    sys.exit(main())
