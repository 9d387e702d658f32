#!/usr/bin/env python3
"""Writes the case targets' seeds (fuzz/seeds/cases/): every preset, coarsened (spacing × 2, 4, 8, …) until it
validates with at most 1,500 particles, so that the fuzzer starts from real, small cases.
Usage: fuzz/seeds/make_case_seeds.py PATH/TO/sph"""
import json, pathlib, subprocess, sys, tempfile

sph = sys.argv[1]
root = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(__file__).parent / "cases"
for preset in sorted((root / "cases").rglob("*.json")):
    case = json.loads(preset.read_text())
    for factor in (1, 2, 4, 8, 16, 32):
        trial = json.loads(json.dumps(case))
        for block in trial["particles"]:
            block["spacing"] *= factor
        text = json.dumps(trial, indent=1)
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            f.write(text)
            f.flush()
            r = subprocess.run([sph, "--json", "validate", f.name], capture_output=True, text=True)
        if r.returncode != 0:
            continue
        if json.loads(r.stdout.splitlines()[-1]).get("particles", 1e9) <= 1500:
            (out / preset.name).write_text(text + "\n")
            print(f"{preset.name}: spacing x{factor}")
            break
    else:
        print(f"{preset.name}: no small valid variant", file=sys.stderr)
