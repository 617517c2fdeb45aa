#!/usr/bin/env python3
"""Lists C++ functions longer than a limit (lines from the opening to the closing brace).

Usage: scripts/function-lengths.py [--limit N] [--exclude GLOB ...] PATH...

A light brace scanner, not a parser: a function body is a brace block opened at namespace or
class scope right after a parameter list (`)` followed only by qualifiers such as const,
noexcept, override, or a trailing return type / constructor initialiser list). Comments, strings
and character literals are skipped. Exits 1 when a function exceeds the limit, so it can guard a
structure rule in a script.
"""
import argparse
import fnmatch
import os
import re
import sys

SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum|extern\s+\"C\")\b[^;{}()]*$")


def strip_code(text):
    """Blanks comments, strings and char literals, keeping newlines (line numbers stay)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append("".join(ch if ch == "\n" else " " for ch in text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    text = strip_code(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # entries: ("scope"|"func"|"block", start_line, name)
    found = []
    last = 0  # index after the last ; { or }
    line = 1
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[last:i]
            in_func = any(kind == "func" for kind, _, _ in stack)
            kind = "block"
            name = ""
            if not in_func:
                flat = " ".join(head.split())
                if SCOPE_WORDS.search(flat) and not re.search(r"\)\s*$", flat.split("=")[0]):
                    kind = "scope"
                elif "(" in flat and not flat.rstrip().endswith("="):
                    core = re.sub(r"\s+", " ", flat)
                    m = re.search(r"([~\w:<>]+(?:operator\s*\S+)?)\s*\(", core)
                    if m and not re.match(r"^(if|for|while|switch|return)\b", m.group(1)):
                        kind = "func"
                        name = m.group(1)
            stack.append((kind, line, name))
            last = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "func":
                    found.append((name, start, line, line - start + 1))
            last = i + 1
        elif c == ";":
            last = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--exclude", action="append", default=[], help="glob of paths to skip")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    files = []
    for p in args.paths:
        if os.path.isdir(p):
            for root, _, names in os.walk(p):
                files += [os.path.join(root, f) for f in names
                          if f.endswith((".cpp", ".hpp", ".h", ".cc"))]
        else:
            files.append(p)
    over = []
    for f in sorted(files):
        if any(fnmatch.fnmatch(f, g) for g in args.exclude):
            continue
        for name, start, end, length in functions(f):
            if length > args.limit:
                over.append((length, f, start, name))
    for length, f, start, name in sorted(over, reverse=True):
        print(f"{length:5d}  {f}:{start}  {name}")
    print(f"{len(over)} function(s) over {args.limit} lines", file=sys.stderr)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
