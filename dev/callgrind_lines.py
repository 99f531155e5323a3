"""Instructions per step by rrl-core source line, inlining included.

callgrind credits an inlined instruction to the innermost frame, which for the step is
usually a line of the standard library (an iterator, a slice index). This script credits
each instruction to the innermost frame that is in ``crates/rrl-core/src`` instead, so
that the counts say which of the step's own lines (which equation) they belong to.
BENCHMARKS.md's tables of instructions by module come from it::

    CARGO_TARGET_DIR=/tmp/prof CARGO_PROFILE_BENCH_DEBUG=line-tables-only \\
        cargo bench -p rrl-core --bench instructions --no-run
    RRL_REGIME=fresh RRL_KERNEL=avx2 valgrind --tool=callgrind --dump-instr=yes \\
        --callgrind-out-file=cg.out --collect-atstart=no --toggle-collect='*measured*' \\
        /tmp/prof/release/deps/instructions-<hash> 2000
    python dev/callgrind_lines.py cg.out /tmp/prof/release/deps/instructions-<hash> 2000

prints instructions per step by file, then the heaviest lines (``--lines N``, 40 by
default), and with ``--show FILE:LINE`` the instructions of that line with objdump's
text. Needs ``addr2line`` and ``objdump`` (binutils).
"""

from __future__ import annotations

import argparse
import collections
import re
import subprocess

OWN = "rrl-core/src/"


def self_costs(out: str, binary: str) -> collections.Counter[int]:
    """Instructions executed at each address of ``binary``, from callgrind's file."""
    counts: collections.Counter[int] = collections.Counter()
    names: dict[str, str] = {}
    obj, addr, after_call = "", 0, False
    for line in open(out):
        m = re.match(r"(c?ob)=\((\d+)\)(?: (.*))?", line)
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3).strip()
            if m.group(1) == "ob":
                obj = names[m.group(2)]
            continue
        if line.startswith("calls="):
            after_call = True  # the next cost line is the call's inclusive cost
            continue
        if not line or line[0] not in "+-*0123456789":
            continue
        parts = line.split()
        a = parts[0]
        if a.startswith(("+", "-")):
            step = int(a[1:], 16) if a[1:].startswith("0x") else int(a[1:])
            addr += step if a[0] == "+" else -step
        elif a != "*":
            addr = int(a, 16) if a.startswith("0x") else int(a)
        if after_call:
            after_call = False
            continue
        if obj.endswith(binary.split("/")[-1]) and len(parts) >= 3:
            counts[addr] += int(parts[2])
    return counts


def own_lines(binary: str, addrs: list[int]) -> dict[int, str]:
    """The innermost rrl-core ``file:line`` of each address's inline chain."""
    text = subprocess.run(
        ["addr2line", "-a", "-i", "-e", binary, *map(hex, addrs)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    where: dict[int, str] = {}
    chains: dict[int, list[str]] = {}
    cur = None
    for line in text.splitlines():
        if line.startswith("0x"):
            cur = int(line, 16)
            chains[cur] = []
        elif cur is not None:
            chains[cur].append(line)
    for a, chain in chains.items():
        own = [c for c in chain if OWN in c]
        key = own[0].split(OWN)[1] if own else (chain[0].split("/")[-1] if chain else "?")
        where[a] = re.sub(r" \(discriminator \d+\)", "", key)
    return where


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("callgrind_out")
    ap.add_argument("binary")
    ap.add_argument("steps", type=int)
    ap.add_argument("--lines", type=int, default=40)
    ap.add_argument("--show", action="append", default=[], metavar="FILE:LINE")
    args = ap.parse_args()
    counts = self_costs(args.callgrind_out, args.binary)
    where = own_lines(args.binary, sorted(counts))
    per_line: collections.Counter[str] = collections.Counter()
    for a, n in counts.items():
        per_line[where.get(a, "?")] += n
    per_file: collections.Counter[str] = collections.Counter()
    for k, n in per_line.items():
        per_file[k.split(":")[0]] += n
    total = sum(counts.values()) / args.steps
    print(f"{total:8.0f} per step in the binary (calls into libc, memmove, not counted)")
    for k, n in per_file.most_common(30):
        print(f"{n / args.steps:8.0f} {k}")
    print("--")
    for k, n in per_line.most_common(args.lines):
        print(f"{n / args.steps:8.0f} {k}")
    if args.show:
        dump = subprocess.run(
            ["objdump", "-d", "--no-show-raw-insn", args.binary],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        text = {}
        for line in dump.splitlines():
            m = re.match(r"\s+([0-9a-f]+):\s+(.*)", line)
            if m:
                text[int(m.group(1), 16)] = m.group(2)
        print("--")
        for a in sorted(counts):
            if where.get(a) in args.show:
                print(f"{counts[a] / args.steps:7.1f} {a:x} {where[a]:28s} {text.get(a, '?')}")


if __name__ == "__main__":
    main()
