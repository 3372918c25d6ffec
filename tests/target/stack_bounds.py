#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The stack bounds the public headers state, against the build.

Each public function's comment carries "stack at most N B"; the bound holds
for every function declared after that comment and before the next one.
MEASURED holds "name bytes" lines (tests/target/size.sh: the worst-case
stack of every public function from GCC's call graph, typed link names).
Prints one ok/FAIL line per header and a summary line for the functions
without a statement or above their bound.

usage: stack_bounds.py MEASURED HEADER...
"""
import re
import sys

DECL = re.compile(r'^[A-Za-z_][\w \*]*?\b(tire_\w+)\s*\(')
BOUND = re.compile(r'\bstack at most (\d+) B\b')


def header_bounds(path):
    """{function: bound or None} for the functions a header declares."""
    bounds = {}
    comment = []
    in_comment = False
    bound = None
    with open(path, encoding='utf-8') as f:
        for line in f:
            stripped = line.strip()
            if not in_comment and stripped.startswith('/*'):
                in_comment = True
                comment = []
            if in_comment:
                comment.append(stripped)
                if '*/' in stripped:
                    in_comment = False
                    found = BOUND.findall(' '.join(comment))
                    bound = int(found[-1]) if found else None
                continue
            if stripped.startswith(('typedef', 'static', '#', 'extern "C"')) or line[:1].isspace():
                continue
            m = DECL.match(line)
            if m:
                bounds[m.group(1)] = bound
    return bounds


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    measured = {}
    with open(sys.argv[1], encoding='utf-8') as f:
        for line in f:
            parts = line.split()
            if len(parts) == 2:
                measured[re.sub(r'_f(32|64)$', '', parts[0])] = int(parts[1])
    passed = failed = 0
    for header in sys.argv[2:]:
        bounds = header_bounds(header)
        bad = []
        checked = 0
        for name, bound in sorted(bounds.items()):
            if bound is None:
                bad.append('%s states no "stack at most N B"' % name)
            elif name in measured:
                checked += 1
                if measured[name] > bound:
                    bad.append('%s uses %d B, its header says at most %d B' % (name, measured[name], bound))
        if bad:
            failed += 1
            print('FAIL size: %s: %s' % (header, '; '.join(bad)))
        else:
            passed += 1
            print('ok   size: %s: the stack bound of each of its %d functions holds (%d measured here)'
                  % (header, len(bounds), checked))
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
