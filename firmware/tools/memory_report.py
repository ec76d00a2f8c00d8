#!/usr/bin/env python3
"""Memory figures of a firmware image, from files the build already writes.

  memory_report.py code MAP [--cxxfilt arm-none-eabi-c++filt]
      Bytes of code (.text) and constants (.rodata) in the linked image, per origin, from the
      linker map (-Wl,-Map). Origin by symbol name, not by object file: template code of the
      library is often linked from the firmware's own object (its COMDAT copy comes first), so
      "library" means every C++ symbol in namespace sidestep (less sidestep::firmware and
      sidestep::port) or Eigen; C symbols go by the archive they come from (libm, libc, ...).

  memory_report.py stack --root REGEX [--recursion REGEX=LEVELS]... CI_FILE_OR_DIR...
      Worst static stack depth from the functions whose demangled names match REGEX, along the
      call graphs of GCC's -fcallgraph-info=su (.ci files, one per object), frames from
      -fstack-usage. Calls to functions without a node (libm, other objects built without the
      flag) count 0 and are listed; "dynamic" frames (alloca) on the worst path are flagged: the
      figure is then a lower bound. Directories are searched for *.ci files. A function that
      calls itself counts one pass, unless --recursion names it with the most levels of it that
      can be on the stack at once (a bound the code guarantees): then its frame counts that many
      times, under the deepest of its other callees.
"""
import argparse
import os
import re
import subprocess
import sys
from collections import defaultdict


def demangle(names, cxxfilt):
    if not names:
        return {}
    try:
        out = subprocess.run([cxxfilt], input="\n".join(names), capture_output=True, text=True,
                             check=True).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        return {n: n for n in names}
    return dict(zip(names, out))


def parse_map(path):
    """(section, symbol, size, object) of every input section placed in the image."""
    rows = []
    placed = False
    pending = None  # a long section name on its own line; address, size, file on the next
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("Linker script and memory map"):
                placed = True
                continue
            if not placed:
                continue
            m = re.match(r"^ (\.(?:text|rodata)[^\s]*)\s*$", line)
            if m:
                pending = m.group(1)
                continue
            m = re.match(r"^ (\.(?:text|rodata)[^\s]*)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$",
                         line)
            if m and (m.group(1) or pending):
                name = m.group(1) or pending
                pending = None
                size = int(m.group(3), 16)
                if size:
                    kind = "text" if name.startswith(".text") else "rodata"
                    symbol = name.split(".", 2)[2] if name.count(".") >= 2 else ""
                    rows.append((kind, symbol, size, m.group(4).strip()))
                continue
            pending = None
    return rows


def origin(symbol, demangled, obj):
    archive = re.search(r"([^/\\(]+\.a)\(", obj)
    if symbol.startswith("_Z"):
        d = demangled.get(symbol, symbol)
        if d.startswith(("sidestep::firmware::", "sidestep::port::")) or "sidestep::firmware::" in d:
            return "firmware + port"
        if "sidestep::" in d or d.startswith("Eigen::") or "Eigen::" in d.split("(")[0]:
            return "library (sidestep + Eigen)"
    if archive:
        a = archive.group(1)
        if a == "libsidestep.a":
            return "library (sidestep + Eigen)"
        return {"libm.a": "libm", "libc.a": "newlib libc", "libc_nano.a": "newlib libc",
                "libgcc.a": "libgcc", "libstdc++.a": "libstdc++", "libstdc++_nano.a": "libstdc++",
                "librdimon.a": "newlib rdimon", "librdimon_nano.a": "newlib rdimon"}.get(a, a)
    if re.search(r"crt[^/]*\.o$|crt0", obj):
        return "C runtime start-up"
    return "firmware + port"


def code_report(args):
    rows = parse_map(args.map)
    names = sorted({s for _, s, _, _ in rows if s.startswith("_Z")})
    demangled = demangle(names, args.cxxfilt)
    sums = defaultdict(lambda: {"text": 0, "rodata": 0})
    for kind, symbol, size, obj in rows:
        sums[origin(symbol, demangled, obj)][kind] += size
    total = {"text": sum(v["text"] for v in sums.values()),
             "rodata": sum(v["rodata"] for v in sums.values())}
    print(f"{'code in the image, by origin':34} {'.text':>8} {'.rodata':>8}")
    for k in sorted(sums, key=lambda k: -sums[k]["text"]):
        print(f"  {k:32} {sums[k]['text']:8d} {sums[k]['rodata']:8d}")
    print(f"  {'total':32} {total['text']:8d} {total['rodata']:8d}")
    if args.library_text_target:
        lib = sums["library (sidestep + Eigen)"]["text"]
        verdict = "met" if lib <= args.library_text_target else "MISSED"
        print(f"target library .text <= {args.library_text_target} bytes: {lib}, {verdict}")


def parse_ci(paths):
    nodes = {}  # mangled name -> (label, bytes, dynamic)
    edges = defaultdict(set)
    node_re = re.compile(r'node: \{ title: "([^"]*)" label: "((?:[^"\\]|\\.)*)"')
    edge_re = re.compile(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"')

    def key(title):
        return title.rsplit(":", 1)[-1]  # "file.cpp:mangled" (defined here) or "mangled"

    for p in paths:
        with open(p, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for m in node_re.finditer(text):
            label = m.group(2)
            su = re.search(r"(\d+) bytes \((static|dynamic[^)]*)\)", label)
            if su is None:
                continue  # a declaration only: no frame known here
            k = key(m.group(1))
            size = int(su.group(1))
            dyn = su.group(2) != "static"
            if k not in nodes or nodes[k][1] < size:
                nodes[k] = (label.split("\\n")[0], size, dyn)
        for m in edge_re.finditer(text):
            edges[key(m.group(1))].add(key(m.group(2)))
    return nodes, edges


def ci_files(paths):
    files = []
    for p in paths:
        if os.path.isdir(p):
            for d, _, names in os.walk(p):
                files += [os.path.join(d, n) for n in sorted(names) if n.endswith(".ci")]
        else:
            files.append(p)
    return files


def stack_report(args):
    args.ci = ci_files(args.ci)
    nodes, edges = parse_ci(args.ci)
    root_re = re.compile(args.root)
    roots = [k for k, v in nodes.items() if root_re.search(v[0])]
    if not roots:
        print(f"stack: no function matches {args.root!r} in {len(args.ci)} call graph file(s)")
        return 1
    memo = {}
    unknown = set()
    state = {"recursive": False, "dynamic": False}
    levels_of = []
    for spec in args.recursion:
        pattern, _, levels = spec.rpartition("=")
        levels_of.append((re.compile(pattern), int(levels)))

    def levels(k):
        if k not in edges.get(k, ()):
            return 1
        for pattern, n in levels_of:
            if pattern.search(nodes[k][0]):
                return n
        return 1

    def depth(k, onpath):
        if k in memo:
            return memo[k]
        if k not in nodes:
            unknown.add(k)
            return 0, [k + " (no frame known)"]
        if k in onpath:
            state["recursive"] = True
            return 0, [nodes[k][0] + " (recursion)"]
        onpath.add(k)
        label, size, dyn = nodes[k]
        n = levels(k)
        best, path = 0, []
        for c in sorted(edges.get(k, ())):
            if c == k and n > 1:
                continue  # counted below, n times
            d, p = depth(c, onpath)
            if d > best:
                best, path = d, p
        onpath.discard(k)
        times = f" (x {n} levels)" if n > 1 else ""
        memo[k] = (n * size + best, [f"{n * size:6d}{'+' if dyn else ' '} {label}{times}"] + path)
        return memo[k]

    for r in roots:
        total, path = depth(r, set())
        label = nodes[r][0]
        name = label.split("(")[0].split(" ")[-1]
        inst = label[label.find(" [with"):] if " [with" in label else ""
        print(f"worst static stack from {name}(){inst}: {total} bytes")
        for step in path:
            print("    " + step[:150])
            state["dynamic"] = state["dynamic"] or step[6:7] == "+"
    if state["dynamic"]:
        print("  (a frame marked + is dynamic (alloca): the figure is a lower bound)")
    if state["recursive"]:
        print("  (the call graph has recursion: the figure counts one pass)")
    externals = sorted(demangle(sorted(u for u in unknown if u.startswith("_Z")),
                                args.cxxfilt).values()) + sorted(u for u in unknown
                                                                  if not u.startswith("_Z"))
    if externals:
        print("  counted as 0 (no call graph): " + ", ".join(e[:60] for e in externals[:20]) +
              (" ..." if len(externals) > 20 else ""))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("code")
    c.add_argument("map")
    c.add_argument("--cxxfilt", default="arm-none-eabi-c++filt")
    c.add_argument("--library-text-target", type=int, default=0,
                   help="print whether the library's .text is within this many bytes")
    s = sub.add_parser("stack")
    s.add_argument("--root", required=True)
    s.add_argument("--cxxfilt", default="arm-none-eabi-c++filt")
    s.add_argument("--recursion", action="append", default=[], metavar="REGEX=LEVELS",
                   help="a self-recursive function and the most levels of it on the stack")
    s.add_argument("ci", nargs="+")
    args = ap.parse_args()
    if args.command == "code":
        return code_report(args) or 0
    return stack_report(args)


if __name__ == "__main__":
    sys.exit(main())
