#!/usr/bin/env python3
"""Where a trace's compressed bytes go (docs/trace_format.md, "Why"): per stage, the records'
text bytes, their raw field bits (the sum of the field widths) and the zstd -3 size of the
stage's records alone; then the whole trace's .zst against its raw field bits. With --delta,
also the .zst of the records written as differences from the previous pixel of the row (the
format change considered there, not the format).
    scripts/trace_zst_shares.py [--delta] TRACE...
"""
import subprocess
import sys


def zst(data):
    return len(subprocess.run(["zstd", "-3", "-c"], input=data, capture_output=True,
                              check=True).stdout)


def widths(spec):  # "x:s2.24" -> 26
    i, f = spec.split(":")[1][1:].split(".")
    return int(i) + int(f)


def report(path, delta):
    fields, records, text = {}, {}, {}
    body = False
    with open(path, encoding="ascii") as fh:
        for line in fh:
            if line.startswith("stage "):
                t = line.split()
                fields[t[1]] = [widths(x) for x in t[2:]]
            elif line == "records\n":
                body = True
            elif body and not line.startswith("end "):
                t = line.split()
                records.setdefault(t[2], []).append(
                    (int(t[0]), int(t[1]), [int(kv.split("=")[1], 16) for kv in t[3:]]))
                text.setdefault(t[2], []).append(line)
    raw_total = 0
    print(path)
    for stage, recs in records.items():
        w = fields[stage]
        raw = sum(w) * len(recs) / 8
        raw_total += raw
        z = zst("".join(text[stage]).encode())
        row = f"  {stage:12s} text {sum(map(len, text[stage])):9d}  raw {raw:8.0f}  zst {z:7d}" \
              f"  zst/raw {z / raw:4.0%}"
        if delta:
            out, prev = [], None
            for x, y, v in recs:
                if prev and prev[0] == x - 1 and prev[1] == y:
                    d = [(a - b) & ((1 << n) - 1) for a, b, n in zip(v, prev[2], w)]
                    d = [a - (1 << n) if a >> (n - 1) else a for a, n in zip(d, w)]
                    out.append(f"{x} {y} {stage} d " + " ".join(f"{a:x}" for a in d) + "\n")
                else:
                    out.append(f"{x} {y} {stage} " + " ".join(f"{a:x}" for a in v) + "\n")
                prev = (x, y, v)
            row += f"  delta zst {zst(''.join(out).encode()):7d}"
        print(row)
    with open(path, "rb") as fh:
        z = zst(fh.read())
    print(f"  whole trace: raw {raw_total:.0f}  zst {z}  zst/raw {z / raw_total:.2f}")


delta = "--delta" in sys.argv[1:]
for p in [a for a in sys.argv[1:] if a != "--delta"]:
    report(p, delta)
