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
lane (lanes: 1 for `…sd`, 2 for `…pd` on xmm, 4 on ymm). Comparisons, moves, conversions
and logic are not flops.
"""

import argparse
import re
import subprocess
import sys
from collections import defaultdict

ARITH = re.compile(r"^v?(add|sub|mul|div|sqrt|min|max)(s|p)d$")
FMA = re.compile(r"^vf(n?)m(add|sub)(132|213|231)(s|p)d$")


def flops_of(mnemonic, operands):
    """(flops, packed) of one execution of `mnemonic`, or None if it is not arithmetic."""
    m = ARITH.match(mnemonic)
    f = FMA.match(mnemonic)
    if not m and not f:
        return None
    kind = (m.group(2) if m else f.group(4))
    per_lane = 2 if f else 1
    if kind == "s":
        return per_lane, False
    lanes = 4 if "%ymm" in operands else 2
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
    """{name: address} of the functions of `binary` (demangled)."""
    out = subprocess.run(
        ["nm", "-C", "--defined-only", binary], check=True, capture_output=True, text=True
    ).stdout
    table = {}
    for line in out.splitlines():
        parts = line.split(" ", 2)
        if len(parts) == 3 and parts[1] in "tT":
            table.setdefault(parts[2], int(parts[0], 16))
    return table


def profile(path):
    """{function name: {address: executions}} from a callgrind file dumped with instrs."""
    names = {}
    costs = defaultdict(lambda: defaultdict(int))
    fn = None
    last = 0
    positions = None
    in_call = False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("positions:"):
                positions = line.split()[1:]
                continue
            if line.startswith("fn="):
                fn = compressed(line[3:], names)
                in_call = False
                continue
            if line.startswith("cfn="):
                compressed(line[4:], names)  # a callee's name is defined here too
                continue
            if line.startswith(("calls=",)):
                in_call = True  # the next cost line is the call's inclusive cost
                continue
            if not line or not (line[0] in "0123456789+-*"):
                continue
            parts = line.split()
            token = parts[0]
            if token.startswith("0x"):
                addr = int(token, 16)
            elif token.startswith("+"):
                addr = last + int(token[1:], 16 if token[1:].startswith("0x") else 10)
            elif token.startswith("-"):
                addr = last - int(token[1:], 16 if token[1:].startswith("0x") else 10)
            elif token == "*":
                addr = last
            else:
                addr = int(token)
            last = addr
            if in_call:
                in_call = False
                continue
            # Columns: the positions (instr, maybe line), then the events (Ir first).
            ir = int(parts[len(positions)]) if len(parts) > len(positions) else 0
            if fn is not None:
                costs[fn][addr] += ir
    return costs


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
    costs = profile(args.profile)
    # Callgrind's addresses are where valgrind loaded the binary; find the load offset from
    # a function present in both (the most executed one that nm names).
    offset = None
    for name, by_addr in sorted(costs.items(), key=lambda kv: -sum(kv[1].values())):
        base = re.sub(r"'\d+$", "", name)
        if base in syms:
            first = min(by_addr)
            for cand in (first - syms[base],):
                if all((a - cand) in code for a in list(by_addr)[:50]):
                    offset = cand
                    break
        if offset is not None:
            break
    if offset is None:
        sys.exit("cannot match the profile's addresses to the binary's")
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
