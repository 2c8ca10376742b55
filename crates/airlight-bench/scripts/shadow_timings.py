#!/usr/bin/env python3
"""CPU render time of the example scenes with and without volumetric shadows (issue 11).

    python3 crates/airlight-bench/scripts/shadow_timings.py [--airlight target/release/airlight]
                                                            [--runs 3] [--width 480 --height 270]

Each scene is rendered `runs` times with shadows (the default) and `runs` times with
`--no-volumetric-shadows`, alternately, by the release CLI on one thread (`--threads 1`), and the
user CPU seconds of each child process are recorded (on a shared machine, CPU time is less
disturbed by other jobs than wall time). Prints a Markdown table of the medians and their ratio.
"""
import argparse
import os
import resource
import statistics
import subprocess
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
SCENES = [("stage", []), ("park", []), ("road", []), ("lighthouse", ["--frame", "6"])]


def user_seconds(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--airlight", default=os.path.join(ROOT, "target", "release", "airlight"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--width", type=int, default=480)
    ap.add_argument("--height", type=int, default=270)
    args = ap.parse_args()
    out = os.path.join(tempfile.mkdtemp(prefix="airlight-timings-"), "out.exr")
    print(f"{args.width}x{args.height}, 1 spp, auto 1e-4, --threads 1, user CPU s, median of {args.runs}")
    print()
    print("| scene | with volumetric shadows | without | ratio |")
    print("|---|---|---|---|")
    for name, extra in SCENES:
        base = [args.airlight, "render", os.path.join(ROOT, "examples", f"{name}.toml"), "-o", out,
                "--width", str(args.width), "--height", str(args.height), "--threads", "1", *extra]
        on, off = [], []
        for _ in range(args.runs):
            on.append(user_seconds(base))
            off.append(user_seconds(base + ["--no-volumetric-shadows"]))
        a, b = statistics.median(on), statistics.median(off)
        label = name + (" (frame 6)" if extra else "")
        print(f"| {label} | {a:.2f} s | {b:.2f} s | {a / b:.2f}x |", flush=True)


if __name__ == "__main__":
    main()
