#!/usr/bin/env python3
"""The instruction mix of the functions of a callgrind profile (docs/performance.md, "Where
the limit is"): how many instructions each executed, how many of them were floating-point
arithmetic, scalar or packed, and the flops they did.

    valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file=cg.out \\
        target/release/sph run cases/dam_break_2d.json --threads 1 --steps 101
    python3 tools/instruction_mix.py cg.out target/release/sph [--match forces::]

Callgrind counts the executions of every instruction address (`--dump-instr=yes`);
`objdump -d` names the instruction at each address. Flops: an add, subtract, multiply,
divide, square root, minimum or maximum counts one per lane, a fused multiply-add two per
lane (lanes: 1 for `…sd` and `…ss`, 2 for `…pd` and 4 for `…ps` on xmm, twice that on
ymm). Comparisons, moves, conversions
and logic are not flops.
"""

import argparse
import os
import re
import subprocess
import sys
from collections import Counter, defaultdict

ARITH = re.compile(r"^v?(add|sub|mul|div|sqrt|min|max)(s|p)(d|s)$")
FMA = re.compile(r"^vf(n?)m(add|sub)(132|213|231)(s|p)(d|s)$")


def flops_of(mnemonic, operands):
    """(flops, packed) of one execution of `mnemonic`, or None if it is not arithmetic."""
    m = ARITH.match(mnemonic)
    f = FMA.match(mnemonic)
    if not m and not f:
        return None
    kind, width = (m.group(2), m.group(3)) if m else (f.group(4), f.group(5))
    per_lane = 2 if f else 1
    if kind == "s":
        return per_lane, False
    lanes = (4 if "%ymm" in operands else 2) * (2 if width == "s" else 1)
    return per_lane * lanes, True


def disassemble(binary):
    """{address: (mnemonic, operands)} of every instruction of `binary`."""
    out = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", binary],
        check=True, capture_output=True, text=True,
    ).stdout
    table = {}
    line_re = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = line_re.match(line)
        if m:
            table[int(m.group(1), 16)] = (m.group(2), m.group(3))
    return table


def symbols(binary):
    """[(name, address)] of the functions of `binary` (demangled: generic functions repeat)."""
    out = subprocess.run(
        ["nm", "-C", "--defined-only", binary], check=True, capture_output=True, text=True
    ).stdout
    table = []
    for line in out.splitlines():
        parts = line.split(" ", 2)
        if len(parts) == 3 and parts[1] in "tT":
            table.append((parts[2], int(parts[0], 16)))
    return table


def profile(path, binary):
    """{function name: {address: executions}} of the functions of `binary` (other objects,
    such as libc, left out) from a callgrind file dumped with `--dump-instr=yes`."""
    names = {}
    objects = {}
    costs = defaultdict(lambda: defaultdict(int))
    fn = None
    ob = None
    last = 0
    positions = None
    in_call = False
    ours = os.path.realpath(binary)
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("positions:"):
                positions = line.split()[1:]
                continue
            if line.startswith("ob="):
                ob = compressed(line[3:], objects)
                continue
            if line.startswith("cob="):
                compressed(line[4:], objects)
                continue
            if line.startswith("fn="):
                fn = compressed(line[3:], names)
                in_call = False
                continue
            if line.startswith("cfn="):
                compressed(line[4:], names)  # a callee's name is defined here too
                continue
            if line.startswith("calls="):
                in_call = True  # the next cost line is the call's inclusive cost
                continue
            if not line or line[0] not in "0123456789+-*":
                continue
            parts = line.split()
            token = parts[0]
            if token.startswith("0x"):
                addr = int(token, 16)
            elif token[0] in "+-":
                step = int(token[1:], 16 if token[1:].startswith("0x") else 10)
                addr = last + step if token[0] == "+" else last - step
            elif token == "*":
                addr = last
            else:
                addr = int(token)
            last = addr
            if in_call:
                in_call = False
                continue
            # Columns: the positions (instr, then line), then the events (Ir first).
            if fn is not None and ob is not None and os.path.realpath(ob) == ours:
                ir = int(parts[len(positions)]) if len(parts) > len(positions) else 0
                costs[fn][addr] += ir
    return costs


def load_offset(costs, syms, code):
    """Where valgrind loaded the binary: of the offsets that put a profiled function's first
    address on a symbol of the same name (generic functions share a name), the one under
    which the executed addresses are instruction starts of the disassembly."""
    by_name = defaultdict(list)
    for name, addr in syms:
        by_name[name].append(addr)
    votes = Counter()
    for name, by_addr in costs.items():
        for addr in by_name.get(re.sub(r"'\d+$", "", name), []):
            votes[min(by_addr) - addr] += 1
    addresses = [a for by_addr in costs.values() for a in by_addr]
    for offset, _ in votes.most_common(5):
        if sum((a - offset) in code for a in addresses) >= 0.99 * len(addresses):
            return offset
    sys.exit("cannot match the profile's addresses to the binary's instructions")


def compressed(token, names):
    """Callgrind's name compression: `(id) name` defines, `(id)` refers."""
    m = re.match(r"^\((\d+)\)(?: (.*))?$", token)
    if not m:
        return token
    if m.group(2) is not None:
        names[m.group(1)] = m.group(2)
    return names.get(m.group(1), token)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("profile")
    ap.add_argument("binary")
    ap.add_argument("--match", default="", help="only functions whose name contains this")
    ap.add_argument("--top", type=int, default=8)
    args = ap.parse_args()
    code = disassemble(args.binary)
    syms = symbols(args.binary)
    costs = profile(args.profile, args.binary)
    if os.path.getmtime(args.binary) > os.path.getmtime(args.profile):
        sys.exit(f"{args.binary} is newer than {args.profile}: profile the binary you name")
    offset = load_offset(costs, syms, code)
    rows = []
    for name, by_addr in costs.items():
        if args.match not in name:
            continue
        total = fp = packed = flops = 0
        for addr, n in by_addr.items():
            total += n
            ins = code.get(addr - offset)
            if ins is None:
                continue
            got = flops_of(*ins)
            if got:
                fp += n
                flops += n * got[0]
                if got[1]:
                    packed += n
        rows.append((total, fp, packed, flops, name))
    rows.sort(reverse=True)
    grand = [sum(r[k] for r in rows) for k in range(4)]
    print(f"{'instructions':>14} {'fp arith':>12} {'packed':>7} {'flops':>14}  function")
    for total, fp, packed, flops, name in rows[: args.top]:
        share = 100.0 * packed / fp if fp else 0.0
        print(f"{total:14,d} {fp:12,d} {share:6.1f}% {flops:14,d}  {name[:90]}")
    total, fp, packed, flops = grand
    share = 100.0 * packed / fp if fp else 0.0
    print(f"{total:14,d} {fp:12,d} {share:6.1f}% {flops:14,d}  all matched ({len(rows)} functions)")


if __name__ == "__main__":
    main()
