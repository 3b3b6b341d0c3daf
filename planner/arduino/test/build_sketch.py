#!/usr/bin/env python3
"""Builds an Arduino sketch the way the Arduino IDE 1.8 / arduino-cli build
does for the AVR core (platform.txt of arduino:avr 1.8.x), with avr-gcc:

  1. the sketch's .ino files joined into one .cpp, `#include <Arduino.h>`
     put first and a prototype inserted for every function it defines (the
     IDE's ctags step), `#line` directives keeping the .ino's line numbers;
  2. the core compiled into core.a, every source under the library's src/
     and the sketch compiled with the core's flags, the library's src/ on
     the include path;
  3. linked with LTO and --gc-sections, .hex and .eep written, and the
     sizes printed as the IDE prints them (avr-size -A).

  4. with --runner (sketch_run), run on the simulated part (simavr) with
     lines typed into its Serial, and what it prints checked (--expect).

Fails when a step fails, when a compile warns (-Wall -Wextra, the IDE's
"All" warnings), when flash or RAM exceed the board's, when a symbol that
must be in flash is not, or when the run does not print what it should.
With --expect-error the compile must fail, saying so.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

# compiler.cpp.flags / compiler.c.elf.flags of arduino:avr 1.8.x. The
# standard is the platform's -std=gnu++11; the library's -std=gnu++14 comes
# after it as compiler.cpp.extra_flags (platform.local.txt), as a user sets it.
CPP_FLAGS = ["-c", "-g", "-Os", "-std=gnu++11", "-fpermissive", "-fno-exceptions", "-ffunction-sections",
             "-fdata-sections", "-fno-threadsafe-statics", "-Wno-error=narrowing", "-MMD", "-flto"]
C_FLAGS = ["-c", "-g", "-Os", "-std=gnu11", "-ffunction-sections", "-fdata-sections", "-MMD", "-flto",
           "-fno-fat-lto-objects"]
ELF_FLAGS = ["-Os", "-g", "-flto", "-fuse-linker-plugin", "-Wl,--gc-sections"]
WARNINGS = ["-Wall", "-Wextra"]  # preferences: compiler warnings "All"

KEYWORDS = {"if", "for", "while", "switch", "return", "else", "do", "case", "sizeof", "catch", "defined"}


def run(cmd, what, expect_ok=True):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if expect_ok and p.returncode != 0:
        sys.exit("%s failed:\n%s\n%s" % (what, " ".join(cmd), p.stdout))
    return p


def blank_comments_and_strings(text):
    """The text with comments, strings and characters blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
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
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def prototypes(code):
    """(line of the first function definition, [(line, prototype)]) for the
    functions defined at file scope that have no declaration before."""
    plain = blank_comments_and_strings(code)
    # Depth of braces and parentheses at each offset: only file scope counts.
    depth, d = [0] * (len(plain) + 1), 0
    for i, c in enumerate(plain):
        depth[i] = d
        if c in "{(":
            d += 1
        elif c in "})":
            d -= 1
    head = re.compile(r"^[ \t]*((?:[A-Za-z_][\w:<>,]*[\s\*&]+)+)([A-Za-z_]\w*)\s*\(([^;{}()]*)\)\s*(?:const\s*)?\{",
                      re.M)
    found, first = [], None
    for m in head.finditer(plain):
        if depth[m.start()] != 0 or m.group(2) in KEYWORDS:
            continue
        ret = " ".join(m.group(1).split())
        if re.match(r"(namespace|class|struct|enum|union|typedef|return|else)\b", ret):
            continue
        line = plain.count("\n", 0, m.start()) + 1
        if first is None:
            first = line
        name = m.group(2)
        # Declared before at file scope (a call elsewhere is no declaration).
        declared = re.finditer(r"\b%s\s*\([^;{}]*\)\s*;" % re.escape(name), plain[:m.start()])
        if any(depth[d.start()] == 0 for d in declared):
            continue
        args = " ".join(code[m.start(3):m.end(3)].split())
        found.append((line, "%s %s(%s);" % (ret, name, args)))
    return first, found


def preprocess(sketch_dir, build_dir):
    """The sketch as the IDE hands it to the compiler: build_dir/sketch/<name>.ino.cpp."""
    name = os.path.basename(os.path.normpath(sketch_dir))
    inos = sorted(f for f in os.listdir(sketch_dir) if f.endswith(".ino"))
    main = name + ".ino"
    if main not in inos:
        sys.exit("%s: no %s" % (sketch_dir, main))
    inos.remove(main)
    out_dir = os.path.join(build_dir, "sketch")
    shutil.copytree(sketch_dir, out_dir)
    parts = []
    for f in [main] + inos:
        path = os.path.abspath(os.path.join(sketch_dir, f))
        with open(path) as fh:
            parts.append('#line 1 "%s"\n' % path + fh.read())
    code = "".join(parts)
    first, protos = prototypes(code)
    lines = code.split("\n")
    main_path = os.path.abspath(os.path.join(sketch_dir, main))
    if first is not None:
        # Line numbers count the joined text's lines, the first #line included.
        block = []
        for line, proto in protos:
            block.append('#line %d "%s"' % (line - 1, main_path))
            block.append(proto)
        block.append('#line %d "%s"' % (first - 1, main_path))
        lines[first - 1:first - 1] = block
    cpp = os.path.join(out_dir, main + ".cpp")
    with open(cpp, "w") as fh:
        fh.write("#include <Arduino.h>\n" + "\n".join(lines))
    return cpp, [p for _, p in protos]


def sources(folder, exts):
    for root, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith(exts):
                yield os.path.join(root, f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sketch", required=True)
    ap.add_argument("--library", required=True, help="the library folder (library.properties, src/)")
    ap.add_argument("--core", required=True, help="the folder holding Arduino.h and the core's sources")
    ap.add_argument("--mcu", required=True)
    ap.add_argument("--board", required=True, help="ARDUINO_<board> define, e.g. AVR_UNO")
    ap.add_argument("--max-flash", type=int, required=True)
    ap.add_argument("--max-ram", type=int, required=True)
    ap.add_argument("--std", default="gnu++14", help="compiler.cpp.extra_flags=-std=<this>; 'none' for the IDE's default")
    ap.add_argument("--flash-symbol", action="append", default=[], help="a symbol that must be in flash")
    ap.add_argument("--expect-error", help="the compile must fail with this text")
    ap.add_argument("--runner", help="sketch_run, to run the ELF in simavr")
    ap.add_argument("--run-ms", type=int, default=2000, help="simulated milliseconds to run")
    ap.add_argument("--type", action="append", default=[],
                    help="AT_MS:LINE typed at that moment, or @AT_MS:FILE for each line of a file")
    ap.add_argument("--expect", action="append", default=[],
                    help="COUNT:REGEX: at least COUNT printed lines match REGEX")
    ap.add_argument("--forbid", action="append", default=[], help="REGEX no printed line may match")
    ap.add_argument("--tools", default="avr-", help="prefix of avr-g++, avr-gcc, avr-gcc-ar, avr-size...")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    t = a.tools
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    defines = ["-mmcu=" + a.mcu, "-DF_CPU=16000000L", "-DARDUINO=10819", "-DARDUINO_" + a.board, "-DARDUINO_ARCH_AVR"]
    extra = [] if a.std == "none" else ["-std=" + a.std]
    includes = ["-I" + a.core, "-I" + os.path.join(a.library, "src")]

    def cxx(src, obj):
        return [t + "g++"] + CPP_FLAGS + WARNINGS + defines + extra + includes + [src, "-o", obj]

    cpp, protos = preprocess(a.sketch, a.out)
    print("prototypes added: " + (" ".join(protos) if protos else "none"))
    sketch_obj = cpp + ".o"
    if a.expect_error:
        p = run(cxx(cpp, sketch_obj), "compiling the sketch", expect_ok=False)
        if p.returncode == 0 or a.expect_error not in p.stdout:
            sys.exit("the compile should have failed with '%s':\n%s" % (a.expect_error, p.stdout))
        first = next((l for l in p.stdout.splitlines() if "error" in l), "")
        print("refused as it should be: " + first.strip())
        return

    warnings = []
    objs = []
    for src in sources(os.path.join(a.library, "src"), (".cpp", ".c")):
        obj = os.path.join(a.out, "lib-" + os.path.basename(src) + ".o")
        cmd = cxx(src, obj) if src.endswith(".cpp") else [t + "gcc"] + C_FLAGS + WARNINGS + defines + includes + [src, "-o", obj]
        warnings.append(run(cmd, "compiling " + src).stdout)
        objs.append(obj)
    p = run(cxx(cpp, sketch_obj), "compiling the sketch")
    warnings.append(p.stdout)
    core_objs = []
    for src in sources(a.core, (".cpp",)):
        obj = os.path.join(a.out, "core-" + os.path.basename(src) + ".o")
        warnings.append(run(cxx(src, obj), "compiling the core " + src).stdout)
        core_objs.append(obj)
    core_a = os.path.join(a.out, "core.a")
    run([t + "gcc-ar", "rcs", core_a] + core_objs, "archiving the core")
    said = "".join(warnings)
    if "warning:" in said:
        sys.exit("the build warns:\n" + said)

    elf = os.path.join(a.out, os.path.basename(os.path.normpath(a.sketch)) + ".ino.elf")
    run([t + "gcc", "-w"] + ELF_FLAGS + ["-mmcu=" + a.mcu, "-o", elf, sketch_obj] + objs + [core_a, "-L" + a.out, "-lm"],
        "linking")
    run([t + "objcopy", "-O", "ihex", "-j", ".eeprom", "--set-section-flags=.eeprom=alloc,load", "--no-change-warnings",
         "--change-section-lma", ".eeprom=0", elf, elf[:-4] + ".eep"], "writing the .eep")
    run([t + "objcopy", "-O", "ihex", "-R", ".eeprom", elf, elf[:-4] + ".hex"], "writing the .hex")

    sizes = run([t + "size", "-A", elf], "avr-size").stdout
    print(sizes.rstrip())
    sec = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\.\w+)\s+(\d+)\s+\d+", sizes, re.M)}
    flash = sec.get(".text", 0) + sec.get(".data", 0) + sec.get(".bootloader", 0)
    ram = sec.get(".data", 0) + sec.get(".bss", 0) + sec.get(".noinit", 0)
    print("Sketch uses %d bytes (%d%%) of program storage space. Maximum is %d bytes." %
          (flash, flash * 100 // a.max_flash, a.max_flash))
    print("Global variables use %d bytes (%d%%) of dynamic memory, leaving %d bytes for local variables. "
          "Maximum is %d bytes." % (ram, ram * 100 // a.max_ram, a.max_ram - ram, a.max_ram))
    print("SIZE %s %s flash=%d ram=%d" % (os.path.basename(os.path.normpath(a.sketch)), a.mcu, flash, ram))
    if flash > a.max_flash or ram > a.max_ram:
        sys.exit("the sketch does not fit the %s" % a.mcu)

    if a.flash_symbol:
        symbols = run([t + "nm", elf], "avr-nm").stdout
        for s in a.flash_symbol:
            # As LTO may name it: _ZL9planImage.lto_priv.50 for planImage.
            m = re.search(r"^([0-9a-f]+) (\w) (?:_ZL\d+)?%s(?:\.lto_priv\.\d+)?$" % re.escape(s), symbols, re.M)
            if not m:
                sys.exit("%s is not in the program" % s)
            # Data memory starts at 0x800000 in AVR ELF files: flash is below.
            if int(m.group(1), 16) >= 0x800000:
                sys.exit("%s is in RAM (0x%s), not in flash" % (s, m.group(1)))
            print("%s is in flash at 0x%s" % (s, m.group(1)))

    if a.runner:
        simulate(a, elf)


def simulate(a, elf):
    """Runs the ELF with sketch_run (simavr) for --run-ms of simulated time,
    typing the --type lines, and checks what the sketch printed on USART0
    against each --expect COUNT:REGEX (at least COUNT lines match)."""
    typed = []
    for t in a.type:
        if t.startswith("@"):  # @AT_MS:FILE: every line of the file, at that moment
            at, path = t[1:].split(":", 1)
            with open(path) as f:
                typed += ["%s:%s" % (at, l.rstrip("\n")) for l in f]
        else:
            typed.append(t)
    p = run([a.runner, a.mcu, elf, str(a.run_ms)] + typed, "running the sketch in simavr")
    lines = p.stdout.splitlines()
    print("simavr, %d ms: the sketch printed %d lines:" % (a.run_ms, len(lines)))
    for l in lines[:40]:
        print("  | " + l)
    if len(lines) > 40:
        print("  | ... %d more" % (len(lines) - 40))
    for e in a.expect:
        count, regex = e.split(":", 1)
        n = sum(1 for l in lines if re.match(regex, l))
        if n < int(count):
            sys.exit("the sketch printed %d lines matching '%s' in simavr, not %s or more" % (n, regex, count))
        print("%d lines match '%s'" % (n, regex))
    for regex in a.forbid:
        bad = [l for l in lines if re.match(regex, l)]
        if bad:
            sys.exit("the sketch printed what it should not (%s): %s" % (regex, bad[0]))


if __name__ == "__main__":
    main()
