#!/usr/bin/env python3
"""check-includes.py [--self-test] [ROOT] — the folders' include rules of
docs/architecture.md, checked on every `#include "..."` of the tree.

A folder depends only downward: each layer below may include itself and the
layers listed for it, nothing else. The rules are a table (LAYERS); the
table itself must be free of cycles (checked too). Tests (tests/) and the
generated code (build/gen) are not checked; generated headers are layers
others may include (the DBC's codec, the lcm-gen types).

A quoted include is resolved as the compiler does: the including file's
folder first, then the build's -I folders in the Makefile's order. An
include that resolves to nothing in the tree and is not a generated header
is an error too (a stale path hides an edge).

Also, for the run's supervisor (host/run/): no function-level `static`
variable (two jobs must be able to run in one process).

Exit 0 clean; 1 with one line per violation. --self-test: the checker on
a small tree of its own with one forbidden edge and one clean tree.
"""
import os
import re
import sys
import tempfile

# layer -> the layers it may include (itself always)
# (the firmware layer is firmware/ and the HAL interface hal/hal.h, which the
# control core is written against: they include each other)
LAYERS = {
    "firmware": [],
    "can-gen": ["firmware"],
    "lcm-gen": [],
    "proto/common": ["firmware"],
    "proto/lcm": ["proto/common", "firmware", "lcm-gen"],
    "proto/can": ["proto/common", "firmware", "can-gen"],
    "sim": ["firmware"],
    "hal/sim": ["firmware", "proto/common", "sim"],
    "hal/lcm": ["firmware", "proto/common", "proto/lcm"],
    "hal/socketcan": ["firmware", "proto/common", "proto/can", "can-gen"],
    "hal/cortexm": ["firmware", "can-gen"],
    "host": ["firmware", "can-gen", "lcm-gen", "proto/common", "proto/lcm", "proto/can", "sim",
             "hal/sim", "hal/lcm", "hal/socketcan"],
}
# the compiler's -I folders, in the Makefile's order (after the file's own folder)
INCLUDE_DIRS = ["firmware", "host", "hal", "build/gen", "hal/lcm", "hal/sim", "hal/socketcan", "proto/common",
                "proto/lcm", "proto/can", "proto", "sim", "hal/cortexm"]
CHECKED = ("firmware", "hal", "proto", "sim", "host")
SOURCE = re.compile(r".*\.(c|h|cpp|hpp|inc|def)$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(rel):
    """The layer of a tree path (posix, relative), or None (not checked)."""
    if rel == "hal/hal.h":
        return "firmware"
    if rel.startswith("sim/bench/"):
        return "host"  # a program over the simulator (the benchmark), like the command line
    parts = rel.split("/")
    if parts[0] in ("firmware", "sim", "host"):
        return parts[0]
    if parts[0] in ("hal", "proto") and len(parts) > 2:
        return parts[0] + "/" + parts[1]
    return None


def generated_layer(name):
    base = os.path.basename(name)
    if name.startswith("lcmtypes/") or base.startswith("weldtrack_"):
        return "lcm-gen"
    if base in ("wt_can.h", "wt_can_db.h", "wt_can_probe_tab.h"):
        return "can-gen"
    if base in ("presets.c", "version.h"):  # build/gen: the robot presets, the version (host/main.c)
        return "host"
    return None


def cycles(table):
    """A list of layers in a cycle of the rules, or []."""
    state = {}

    def visit(n, path):
        state[n] = 1
        for m in table.get(n, []):
            if state.get(m) == 1:
                return path[path.index(m):] + [m] if m in path else [n, m]
            if not state.get(m):
                c = visit(m, path + [m])
                if c:
                    return c
        state[n] = 2
        return []

    for n in table:
        if not state.get(n):
            c = visit(n, [n])
            if c:
                return c
    return []


def function_statics(path):
    """Lines of function-level static variables (inside braces) in a C file."""
    out, depth = [], 0
    for no, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
        code = re.sub(r"//.*|/\*.*?\*/|\"(\\.|[^\"])*\"|'(\\.|[^'])*'", "", line)
        if depth > 0 and re.match(r"\s*static\b", code):
            out.append(no)
        depth += code.count("{") - code.count("}")
    return out


def check(root, table=LAYERS):
    bad = []
    c = cycles(table)
    if c:
        bad.append("the include rules have a cycle: " + " -> ".join(c))
    for top in CHECKED:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not SOURCE.match(f):
                    continue
                path = os.path.join(dirpath, f)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                src = layer_of(rel)
                if src is None:
                    continue
                if rel.startswith("host/run/") and f.endswith(".c"):
                    for no in function_statics(path):
                        bad.append(f"{rel}:{no}: a function-level static variable in the supervisor")
                for no, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    name = m.group(1)
                    target = None
                    for d in [os.path.dirname(rel)] + INCLUDE_DIRS:
                        cand = os.path.normpath(os.path.join(d, name)).replace(os.sep, "/")
                        if os.path.isfile(os.path.join(root, cand)):
                            target = cand
                            break
                    dst = layer_of(target) if target else generated_layer(name)
                    if target and dst is None and target.startswith("build/gen/"):
                        dst = generated_layer(name)
                    if dst is None:
                        bad.append(f"{rel}:{no}: #include \"{name}\" resolves to nothing the rules know")
                        continue
                    if dst != src and dst not in table.get(src, []):
                        allowed = ", ".join([src] + table.get(src, []))
                        bad.append(f"{rel}:{no}: #include \"{name}\" ({target or 'generated'}): {src} -> {dst} "
                                   f"is not allowed ({src} may include: {allowed})")
    return bad


def self_test():
    with tempfile.TemporaryDirectory() as t:
        def w(rel, text):
            p = os.path.join(t, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            open(p, "w").write(text)
        w("firmware/wt_a.h", "int a(void);\n")
        w("hal/hal.h", '#include "wt_a.h"\n')
        w("proto/lcm/p.c", '#include "wt_a.h"\n#include "hal.h"\n')
        w("host/run/r.c", 'static int ok;\nint f(void) { return ok; }\n')
        w("host/h.c", '#include "p.c"\n')
        clean = check(t)
        w("hal/lcm/b.c", '#include "h.c"\n')                           # a HAL back end including host/
        w("host/run/s.c", "int g(void)\n{\n    static int n;\n    return ++n;\n}\n")
        w("proto/can/q.c", '#include "nowhere.h"\n')
        dirty = check(t)
        cyc = check(t, dict(LAYERS, firmware=["host"]))
    ok = (clean == [] and len(dirty) == 3 and any("hal/lcm -> host" in d for d in dirty)
          and any("function-level static" in d for d in dirty) and any("nowhere.h" in d for d in dirty)
          and any("cycle" in d for d in cyc))
    print("check-includes self-test:", "ok" if ok else f"FAILED: clean {clean}, dirty {dirty}, cycle {cyc[:1]}")
    return 0 if ok else 1


def main(argv):
    if "--self-test" in argv:
        return self_test()
    root = next((a for a in argv[1:] if not a.startswith("-")), ".")
    bad = check(root)
    for b in bad:
        print("check-includes:", b)
    n = sum(1 for top in CHECKED for _, _, fs in os.walk(os.path.join(root, top)) for f in fs if SOURCE.match(f))
    print(f"check-includes: {n} files, {len(bad)} violations" + ("" if bad else ": every include follows the layers"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
