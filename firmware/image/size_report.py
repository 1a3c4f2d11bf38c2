#!/usr/bin/env python3
"""size_report.py - flash and RAM use of a pronk Cortex-M image, per section and per module,
from the GNU ld map file; fails (exit 1) above the limits of firmware/image/limits.mk.

  flash = .isr_vector + .text + .rodata + .ARM.extab + .ARM.exidx + .init_array + .data (load)
  RAM   = .data + .bss + .stack (the fixed main stack; there is no heap)

Modules: firmware/core/src/pk_<m>.o -> pk_<m>; robots/<r>.o -> robot_<r>;
policy/<net>/pk_policy_<net>.o -> net_<net>; replay_main.o -> harness; startup_cm7.o ->
startup; lib<x>.a(member) -> lib<x>; *fill* (alignment) -> (fill).
Also lists the run-time helper functions linked from libgcc/libm (soft-float helpers are
reported, and which image functions call them).
Standard library only (plain python3 works)."""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from collections import defaultdict

FLASH_SECTIONS = [".isr_vector", ".text", ".rodata", ".ARM.extab", ".ARM.exidx", ".init_array"]
RAM_SECTIONS = [".data", ".bss", ".stack"]
ALL_SECTIONS = FLASH_SECTIONS + RAM_SECTIONS


def module_of(path: str) -> str:
    if not path:
        return "(linker)"
    m = re.search(r"lib([A-Za-z0-9_+-]+)\.a\(", path)
    if m:
        return "lib" + m.group(1)
    base = os.path.basename(path)
    if "/firmware/core/src/" in path or path.startswith("firmware/core/src/") or "/obj/firmware/core/src/" in path:
        return os.path.splitext(base)[0]
    if "/robots/" in path:
        return "robot_" + os.path.splitext(base)[0]
    if "/policy/" in path:
        return "net_" + os.path.splitext(base)[0].replace("pk_policy_", "")
    if base == "replay_main.o":
        return "harness"
    if base == "startup_cm7.o":
        return "startup"
    return os.path.splitext(base)[0]


def parse_map(path: str):
    """Returns ({out_section: size}, {(out_section, module): size})."""
    with open(path, errors="replace") as f:
        lines = f.read().splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.startswith("Linker script and memory map"))
    except StopIteration:
        raise SystemExit(f"{path}: not a GNU ld map file")
    out_sizes: dict[str, int] = {}
    per: dict[tuple[str, str], int] = defaultdict(int)
    cur = None
    pending = None  # an input section name whose address/size is on the next line
    hexnum = r"0x[0-9a-fA-F]+"
    for l in lines[start + 1:]:
        if not l.strip():
            continue
        # output section header: ".text  0xADDR  0xSIZE" (or name alone, numbers on the next line)
        m = re.match(r"^(\.[\w.]+)\s*(?:(" + hexnum + r")\s+(" + hexnum + r"))?", l)
        if m and not l.startswith(" "):
            name = m.group(1)
            cur = name if name in ALL_SECTIONS else None
            if cur and m.group(3):
                out_sizes[cur] = int(m.group(3), 16)
            elif cur:
                pending = ("__out__", cur)
            continue
        if pending and pending[0] == "__out__":
            m = re.match(r"^\s+(" + hexnum + r")\s+(" + hexnum + r")", l)
            if m:
                out_sizes[pending[1]] = int(m.group(2), 16)
            pending = None
            continue
        if cur is None:
            continue
        m = re.match(r"^ \*fill\*\s+(" + hexnum + r")\s+(" + hexnum + r")", l)
        if m:
            per[(cur, "(fill)")] += int(m.group(2), 16)
            continue
        # input section: " .text.foo  0xADDR 0xSIZE file" or " .text.foo\n   0xADDR 0xSIZE file"
        m = re.match(r"^ ([.\w*(][^\s]*)\s+(" + hexnum + r")\s+(" + hexnum + r")\s*(.*)$", l)
        if m:
            per[(cur, module_of(m.group(4).strip()))] += int(m.group(3), 16)
            pending = None
            continue
        m = re.match(r"^ ([.\w][^\s]*)\s*$", l)
        if m:
            pending = ("in", m.group(1))
            continue
        if pending and pending[0] == "in":
            m = re.match(r"^\s+(" + hexnum + r")\s+(" + hexnum + r")\s*(.*)$", l)
            if m:
                per[(cur, module_of(m.group(3).strip()))] += int(m.group(2), 16)
            pending = None
    return out_sizes, per


def helpers(elf: str, nm: str, objdump: str):
    """Soft-float / libgcc helpers defined in the image, with their callers."""
    try:
        syms = subprocess.run([nm, elf], capture_output=True, text=True, check=True).stdout
        dis = subprocess.run([objdump, "-d", elf], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        return None, str(e)
    names = sorted({l.split()[-1] for l in syms.splitlines()
                    if re.search(r"\s(__aeabi_[a-z0-9]+|__(add|sub|mul|div)[sd]f3|__extendsfdf2|__truncdfsf2)$", l)})
    callers: dict[str, set[str]] = defaultdict(set)
    fn = None
    for l in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", l)
        if m:
            fn = m.group(1)
            continue
        m = re.search(r"\sbl?\s+[0-9a-f]+ <(__aeabi_[a-z0-9]+)>", l)
        if m and fn:
            callers[m.group(1)].add(fn)
    return names, callers


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("map")
    ap.add_argument("--elf")
    ap.add_argument("--bin")
    ap.add_argument("--flash-limit", type=int, required=True)
    ap.add_argument("--ram-limit", type=int, required=True)
    ap.add_argument("--stack", type=int, required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--label", default="")
    a = ap.parse_args()

    out, per = parse_map(a.map)
    flash = sum(out.get(s, 0) for s in FLASH_SECTIONS) + out.get(".data", 0)
    ram = sum(out.get(s, 0) for s in RAM_SECTIONS)
    print(f"== image size {a.label}: {a.map}")
    print("  section        bytes   region")
    for s in ALL_SECTIONS:
        if s in out:
            reg = "flash" if s in FLASH_SECTIONS else ("flash+RAM" if s == ".data" else "RAM")
            print(f"  {s:<12} {out[s]:>8}   {reg}")
    mods = sorted({m for (_, m) in per})
    rows = []
    for m in mods:
        t = sum(per.get((s, m), 0) for s in [".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".init_array"])
        r = per.get((".rodata", m), 0)
        d = per.get((".data", m), 0)
        b = per.get((".bss", m), 0)
        rows.append((t + r + d, m, t, r, d, b))
    rows.sort(reverse=True)
    print("  module             text   rodata     data      bss   flash total")
    for fl, m, t, r, d, b in rows:
        if fl + b == 0:
            continue
        print(f"  {m:<16} {t:>6} {r:>8} {d:>8} {b:>8} {fl:>10}")
    print(f"  {'(stack)':<16} {'':>6} {'':>8} {'':>8} {out.get('.stack', 0):>8}")
    fw_mods = [x for x in rows if x[1].startswith("pk_") or x[1].startswith("robot_") or x[1].startswith("net_")]
    fw_flash = sum(x[0] for x in fw_mods)
    fw_ram = sum(x[4] + x[5] for x in fw_mods)
    print(f"  firmware core + robot + net: flash {fw_flash} B, static RAM {fw_ram} B "
          f"(the controller state pk_jump_t lives in the harness's .bss)")
    if a.bin and os.path.exists(a.bin):
        print(f"  .bin file: {os.path.getsize(a.bin)} B")
    ok = True
    for what, used, lim in (("flash", flash, a.flash_limit), ("RAM", ram, a.ram_limit)):
        pct = 100.0 * used / lim
        status = "OK" if used <= lim else "OVER LIMIT"
        print(f"  {what:<5} {used:>8} / {lim} B  ({pct:5.1f}%, margin {lim - used} B)  {status}")
        ok &= used <= lim
    if out.get(".stack", 0) != a.stack:
        print(f"  stack section {out.get('.stack', 0)} B != PK_STACK_SIZE {a.stack}: linker script out of sync")
        ok = False
    if a.elf:
        names, callers = helpers(a.elf, a.nm, a.objdump)
        if names is None:
            print(f"  (helper scan skipped: {callers})")
        else:
            dbl = [n for n in names if re.match(r"__aeabi_(d|[lu]?[il]?2d|f2d|d2)", n) or "df" in n]
            print(f"  run-time helpers linked: {' '.join(names) if names else 'none'}")
            # which firmware functions reach a soft-double helper (transitively through helpers)
            reach: dict[str, set[str]] = {}
            def reached_from(h: str, seen: set[str]) -> set[str]:
                out: set[str] = set()
                for c in callers.get(h, ()):
                    if c.startswith("__") and c not in seen:
                        seen.add(c)
                        out |= {f"{x} -> {c}" if " -> " not in x else x for x in reached_from(c, seen)}
                    elif not c.startswith("__"):
                        out.add(c)
                return out
            for n in dbl:
                r = reached_from(n, {n})
                if r:
                    reach[n] = r
            fw_paths = sorted({p for v in reach.values() for p in v if p.split(" -> ")[0].startswith("pk_")})
            if dbl:
                print(f"  soft-double helpers linked: {' '.join(dbl)}")
            for p in fw_paths:
                print(f"    firmware path into soft double: {p} -> ... -> soft double (libgcc float->int64 uses double)")
            if dbl and not fw_paths:
                print("    none reachable from pk_* functions")
    if not ok:
        print("size_report: FAILED (limits in firmware/image/limits.mk)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
