#!/usr/bin/env python3
"""The sanitizer builds compile each library and test program in unity batches (scripts/sanitize:
several .cpp files as one), so two files of one target that each define the same name in an
anonymous namespace break that build as soon as the batches put them together. This test fails
when two files of one target define a function, constant, class or type alias of the same name at
file scope inside `namespace {`, naming both; it passes on a tree where every such name is its
file's own. Usage: unity_names_test.py [SOURCE_DIR]"""

import collections
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[2])

# each target's sources, as the CMakeLists group them
TARGETS = {"node_test": sorted(ROOT.glob("tests/node/**/*.cpp"))}
for lib in ["dynamics", "render", "pdu", "config", "dis"]:
    TARGETS[f"{lib}_test"] = sorted(ROOT.glob(f"tests/{lib}/*.cpp"))
for room in ["io", "net", "live", "web", "tools", "sweep", "cli", "dis"]:
    TARGETS[f"node/{room}"] = sorted(ROOT.glob(f"node/{room}/*.cpp"))
for lib in ["dynamics", "render", "pdu", "config"]:
    TARGETS[lib] = sorted(ROOT.glob(f"{lib}/*.cpp"))

FUNCTION = re.compile(r"^(?:static |inline |constexpr |\[\[[^\]]*\]\] )*[\w:<>,\s*&]+?[\s*&](\w+)\([^;]*$")
CONSTANT = re.compile(r"^(?:static )?(?:inline )?(?:constexpr|const) [\w:<>,\s]+?\b(\w+)(?:\[\])?\s*[=({]")
TYPE = re.compile(r"^(?:struct|class|enum class|enum) (\w+)|^using (\w+) =")


def names_of(path):
    """Names defined at file scope in anonymous namespaces of one source."""
    names, anonymous = set(), False
    for line in path.read_text(errors="replace").splitlines():
        if line.startswith("namespace {"):
            anonymous = True
        elif line.startswith("}  // namespace") and "namespace disnode" not in line:
            anonymous = False
        if not anonymous or not line or line[0].isspace() or line.startswith("TEST"):
            continue
        for pattern in (FUNCTION, CONSTANT, TYPE):
            m = pattern.match(line)
            if m:
                names.add(next(g for g in m.groups() if g))
    return names


def main():
    clashes = 0
    for target, files in TARGETS.items():
        where = collections.defaultdict(list)
        for f in files:
            for name in names_of(f):
                where[name].append(f.relative_to(ROOT))
        for name, found in sorted(where.items()):
            if len(found) > 1:
                clashes += 1
                print(f"FAIL {target}: `{name}` is defined in " + ", ".join(map(str, found)))
    if clashes:
        print(f"unity_names: {clashes} names defined in more than one file of a target: give each "
              "its file's own name, or share one definition in a header")
        return 1
    print(f"unity_names: every anonymous-namespace name is its file's own "
          f"({sum(len(f) for f in TARGETS.values())} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
