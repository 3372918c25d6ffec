#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The shape of core/: no circle in its include and call graph, no source
over 900 lines, no cost figure in a comment.

A room is a file without its extension (core/math/tire_math.c and
core/math/tire_math.h are one room). An edge A -> B is an #include "B.h" in
A, or a symbol A's object file uses and B's defines (nm). Objects come from
the build directories given (the f32 and q builds: the integer node's
sources differ). Costs live in docs/benchmarks.md, written by make bench:
a comment that quotes an instruction count goes stale, so none may. Prints
ok/FAIL lines and "N passed, N failed" last.

usage: check_graph.py OBJDIR...
"""
import os
import re
import subprocess
import sys


def room(path):
    return os.path.splitext(os.path.normpath(path))[0]


def include_edges(edges):
    for top, _dirs, files in os.walk('core'):
        for name in files:
            if not name.endswith(('.c', '.h')):
                continue
            path = os.path.join(top, name)
            with open(path, encoding='utf-8') as f:
                for inc in re.findall(r'^#include "([^"]+)"', f.read(), re.M):
                    target = os.path.join('core', inc)
                    if not os.path.exists(target):
                        target = os.path.join(top, inc)
                    if os.path.exists(target) and room(target) != room(path):
                        edges.setdefault(room(path), set()).add(room(target))


def call_edges(edges, objdirs):
    defined = {}
    used = {}
    for objdir in objdirs:
        base = os.path.join(objdir, 'core')
        for top, _dirs, files in os.walk(base):
            for name in files:
                if not name.endswith('.o'):
                    continue
                obj = os.path.join(top, name)
                src = room(os.path.join('core', os.path.relpath(obj, base)))
                out = subprocess.run(['nm', obj], capture_output=True, text=True, check=True).stdout
                for line in out.splitlines():
                    parts = line.split()
                    if len(parts) == 3 and parts[1] in 'TDRB':
                        defined[parts[2]] = src
                    elif len(parts) == 2 and parts[0] == 'U':
                        used.setdefault(src, set()).add(parts[1])
    for src, symbols in used.items():
        for sym in symbols:
            dst = defined.get(sym)
            if dst is not None and dst != src:
                edges.setdefault(src, set()).add(dst)
    return len(defined)


def find_cycle(edges):
    state = {}
    stack = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(edges):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def floors(edges):
    depth = {}

    def d(node):
        if node not in depth:
            depth[node] = 1 + max((d(n) for n in edges.get(node, ())), default=0)
        return depth[node]

    return max((d(n) for n in edges), default=0)


LINES_MAX = 900
COST = re.compile(r'\b\d[\d ]*\s+instructions?\b|\binstructions? (more|less|fewer)\b', re.I)


def core_files():
    for top, _dirs, files in os.walk('core'):
        for name in sorted(files):
            if name.endswith(('.c', '.h')):
                yield os.path.join(top, name)


def long_files():
    out = []
    for path in core_files():
        with open(path, encoding='utf-8') as f:
            n = sum(1 for _ in f)
        if n > LINES_MAX:
            out.append('%s (%d lines)' % (path, n))
    return out


def cost_comments():
    out = []
    for path in core_files():
        with open(path, encoding='utf-8') as f:
            text = f.read()
        for m in re.finditer(r'/\*.*?\*/', text, re.S):
            for hit in COST.finditer(m.group(0)):
                line = text.count('\n', 0, m.start() + hit.start()) + 1
                out.append('%s:%d: %s' % (path, line, hit.group(0).strip()))
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    passed = failed = 0
    edges = {}
    include_edges(edges)
    symbols = call_edges(edges, sys.argv[1:])
    rooms = set(edges) | {n for v in edges.values() for n in v}
    if symbols == 0:
        print('FAIL graph: no core object under ' + ' '.join(sys.argv[1:]) + ' (build first)')
        failed += 1
    cycle = find_cycle(edges)
    if cycle:
        print('FAIL graph: core/ has a circle: ' + ' -> '.join(cycle))
        failed += 1
    else:
        print('ok   graph: core/ has no circle of includes or calls (%d rooms, %d floors)' % (len(rooms), floors(edges)))
        passed += 1
    long = long_files()
    if long:
        print('FAIL graph: core/ files over %d lines: %s' % (LINES_MAX, ', '.join(long)))
        failed += 1
    else:
        print('ok   graph: no core/ file is over %d lines' % LINES_MAX)
        passed += 1
    costs = cost_comments()
    if costs:
        print('FAIL graph: cost figures in core/ comments (they belong in docs/benchmarks.md): ' + '; '.join(costs))
        failed += 1
    else:
        print('ok   graph: no core/ comment quotes an instruction count')
        passed += 1
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
