#!/usr/bin/env python3
"""Checks the generated Arduino library folder as the Arduino IDE and
PlatformIO read it: library.properties (1.5 format, every field the issue
asks for, the project's version), library.json (valid JSON, the same
version, its examples there), keywords.txt (tab separated, known token
types), src/Instinct.h and the core's headers, examples with their .ino,
and the zip holding the same folder.

  check_library.py LIBRARY_DIR ZIP VERSION CORE_INCLUDE_DIR
"""
import json
import os
import sys
import zipfile


def fail(why):
    sys.exit("arduino library: " + why)


def main():
    lib, zpath, version, core = sys.argv[1:5]
    props = {}
    with open(os.path.join(lib, "library.properties")) as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            if "=" not in line:
                fail("library.properties:%d: not key=value: %s" % (n, line))
            k, v = line.split("=", 1)
            props[k] = v
    for k in ("name", "version", "author", "maintainer", "sentence", "paragraph", "category", "url", "architectures"):
        if not props.get(k):
            fail("library.properties has no %s" % k)
    if props["version"] != version:
        fail("library.properties says version %s, the project %s" % (props["version"], version))
    archs = [a.strip() for a in props["architectures"].split(",")]
    if "avr" not in archs or "*" not in archs:
        fail("architectures should be avr and *: %s" % props["architectures"])
    categories = {"Display", "Communication", "Signal Input/Output", "Sensors", "Device Control", "Timing",
                  "Data Storage", "Data Processing", "Other"}
    if props["category"] not in categories:
        fail("category %s is none of the IDE's" % props["category"])

    with open(os.path.join(lib, "library.json")) as f:
        pio = json.load(f)
    if pio.get("version") != version or pio.get("name") != props["name"]:
        fail("library.json names %s %s, library.properties %s %s" %
             (pio.get("name"), pio.get("version"), props["name"], version))
    for ex in pio.get("examples", []):
        for fn in ex["files"]:
            if not os.path.isfile(os.path.join(lib, ex["base"], fn)):
                fail("library.json lists %s/%s, which is not there" % (ex["base"], fn))

    with open(os.path.join(lib, "keywords.txt")) as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            parts = line.split("\t")
            if len(parts) < 2 or parts[1] not in ("KEYWORD1", "KEYWORD2", "KEYWORD3", "LITERAL1"):
                fail("keywords.txt:%d: not 'word<TAB>KEYWORD1|KEYWORD2|KEYWORD3|LITERAL1': %r" % (n, line))

    src = os.path.join(lib, "src")
    want = sorted(f for f in os.listdir(core) if f.endswith(".h")) + ["version.h"]
    have = sorted(os.listdir(os.path.join(src, "instinct")))
    if sorted(want) != have:
        fail("src/instinct holds %s, the core %s" % (have, sorted(want)))
    with open(os.path.join(src, "instinct", "version.h")) as f:
        if 'INSTINCT_VERSION_STRING "%s"' % version not in f.read():
            fail("src/instinct/version.h is not version %s" % version)
    if not os.path.isfile(os.path.join(src, props.get("includes", "Instinct.h"))):
        fail("src/ has no %s" % props.get("includes"))
    examples = sorted(os.listdir(os.path.join(lib, "examples")))
    if len(examples) < 2:
        fail("fewer than two examples: %s" % examples)
    for ex in examples:
        if not os.path.isfile(os.path.join(lib, "examples", ex, ex + ".ino")):
            fail("example %s has no %s.ino" % (ex, ex))

    name = os.path.basename(os.path.normpath(lib))
    files = set()
    for root, _, fs in os.walk(lib):
        for fn in fs:
            files.add(os.path.relpath(os.path.join(root, fn), os.path.dirname(os.path.normpath(lib))))
    with zipfile.ZipFile(zpath) as z:
        zipped = {n for n in z.namelist() if not n.endswith("/")}
    if zipped != files:
        fail("the zip differs from the folder: %s" % sorted(zipped ^ files))
    print("%s %s: %d files, examples %s, architectures %s; zip %s holds the same %d files" %
          (props["name"], version, len(files), ", ".join(examples), props["architectures"],
           os.path.basename(zpath), len(zipped)))


if __name__ == "__main__":
    main()
