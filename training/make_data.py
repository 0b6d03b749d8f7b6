#!/usr/bin/env python3
"""Regenerates jam's SUMO training data: generated road networks, simulated with many seeds,
cut into WOMD scenarios and preprocessed into the reference's pair files.

    python3 -m venv venv && venv/bin/pip install eclipse-sumo==1.29.0
    cargo build --release
    venv/bin/python training/make_data.py --out data/sumo

Writes, under --out:
    nets/<network>.net.xml            the generated networks
    scenarios/<split>/<network>_s<seed>.tfrecord   WOMD Scenario TFRecords (jam eval takes these)
    pairs/<split>/*.npz               `jam preprocess` output (the reference's DrivingData reads these)
    manifest.json                     what was made, with the SUMO version and the commands

The split is by network: no test or validation network is ever simulated for training.
Everything is seeded, so the same command makes the same files.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

# (name, split, netgenerate arguments). Junction control varies per network: traffic lights,
# priority, right-before-left and all-way stops; lanes 1-3; grids, spiders (with guessed
# roundabouts where the centre allows) and random networks. Every network gets sidewalks and
# crossings, so pedestrians cross, and bicycles ride on the road.
NETWORKS = [
    ("grid3_tl_2l", "train", ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "-j", "traffic_light"]),
    ("grid4_pr_1l", "train", ["--grid", "--grid.number", "4", "--grid.length", "100", "-L", "1", "-j", "priority"]),
    ("grid3_rbl_1l", "train", ["--grid", "--grid.number", "3", "--grid.length", "80", "-L", "1", "-j", "right_before_left"]),
    ("grid4x2_tl_3l", "train", ["--grid", "--grid.x-number", "4", "--grid.y-number", "2", "--grid.length", "150", "-L", "3", "-j", "traffic_light", "--turn-lanes", "1"]),
    ("spider5_pr", "train", ["--spider", "--spider.arm-number", "5", "--spider.circle-number", "2", "--spider.space-radius", "90", "-L", "1", "-j", "priority", "--roundabouts.guess"]),
    ("spider6_tl", "train", ["--spider", "--spider.arm-number", "6", "--spider.circle-number", "2", "--spider.space-radius", "110", "-L", "2", "-j", "traffic_light"]),
    ("rand40_pr", "train", ["--rand", "--rand.iterations", "40", "--rand.min-distance", "70", "--rand.max-distance", "180", "--seed", "11", "-L", "2", "--random-lanenumber", "-j", "priority"]),
    ("rand50_tl", "train", ["--rand", "--rand.iterations", "50", "--rand.min-distance", "80", "--rand.max-distance", "200", "--seed", "12", "-L", "2", "-j", "traffic_light"]),
    ("grid3_stop_2l", "train", ["--grid", "--grid.number", "3", "--grid.length", "110", "-L", "2", "-j", "allway_stop"]),
    ("grid4_tl_2l", "valid", ["--grid", "--grid.number", "4", "--grid.length", "130", "-L", "2", "-j", "traffic_light"]),
    ("rand45_pr", "valid", ["--rand", "--rand.iterations", "45", "--rand.min-distance", "75", "--rand.max-distance", "190", "--seed", "21", "-L", "1", "-j", "priority"]),
    ("grid3x4_tl_2l", "test", ["--grid", "--grid.x-number", "3", "--grid.y-number", "4", "--grid.length", "125", "-L", "2", "-j", "traffic_light"]),
    ("spider5_rbl", "test", ["--spider", "--spider.arm-number", "5", "--spider.circle-number", "3", "--spider.space-radius", "80", "-L", "1", "-j", "right_before_left"]),
    ("rand45_tl", "test", ["--rand", "--rand.iterations", "45", "--rand.min-distance", "80", "--rand.max-distance", "190", "--seed", "31", "-L", "2", "--random-lanenumber", "-j", "traffic_light"]),
]

COMMON_NET = ["--sidewalks.guess", "--crossings.guess", "--no-turnarounds.except-deadend",
              "--default.speed", "13.89"]


def run(cmd, **kw):
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL, **kw)


def simulate(sumo_home, jam, net, work, name, seed, sim_s, stride_s, split, out):
    """One seed on one network: trips, a run of SUMO, scenarios and pair files."""
    tools, binary = Path(sumo_home) / "tools", Path(sumo_home) / "bin"
    tmp = Path(tempfile.mkdtemp(prefix=f"{name}_s{seed}_", dir=work))
    trips = []
    # (what, period s, extra randomTrips arguments): cars dominate, with cyclists and walkers.
    for what, period, extra in [
        ("car", 2.0, ["--trip-attributes", 'departLane="best" departSpeed="max"', "--fringe-factor", "20"]),
        ("bike", 9.0, ["--vehicle-class", "bicycle"]),
        ("ped", 5.0, ["--pedestrians"]),
    ]:
        path = tmp / f"{what}.trips.xml"
        run([sys.executable, tools / "randomTrips.py", "-n", net, "--begin", 0, "--end", sim_s,
             "--seed", seed * 10 + len(trips), "--period", period, "--prefix", what,
             "--min-distance", 150, "-o", path, "--validate", *extra])
        trips.append(path)
    fcd = tmp / "fcd.xml"
    run([binary / "sumo", "-n", net, "-r", ",".join(map(str, trips)), "--step-length", "0.1",
         "--begin", 0, "--end", sim_s, "--seed", seed, "--no-step-log", "--no-warnings",
         "--time-to-teleport", "60", "--fcd-output", fcd,
         "--fcd-output.attributes", "x,y,angle,type,speed"])
    record = out / "scenarios" / split / f"{name}_s{seed}.tfrecord"
    run([jam, "sumo-scenarios", "--sumo-net", net, "--fcd", fcd, "--sumo-types", *trips,
         "--stride-s", stride_s, "--name", f"{name}_s{seed}", "--out", record])
    run([jam, "preprocess", record, "--out", out / "pairs" / split])
    shutil.rmtree(tmp)
    return record


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--jam", type=Path, default=Path(__file__).resolve().parent.parent / "target/release/jam")
    p.add_argument("--seeds", type=int, default=4, help="simulations per training network")
    p.add_argument("--eval-seeds", type=int, default=2, help="simulations per validation or test network")
    p.add_argument("--sim-s", type=int, default=500, help="simulated seconds per run")
    p.add_argument("--stride-s", type=float, default=2.0, help="seconds between scenario windows")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--networks", nargs="+", metavar="NAME",
                   help="only these networks of NETWORKS (default: all)")
    args = p.parse_args()
    networks = NETWORKS
    if args.networks:
        unknown = set(args.networks) - {n for n, _, _ in NETWORKS}
        if unknown:
            raise SystemExit(f"unknown networks {sorted(unknown)}; see NETWORKS")
        networks = [n for n in NETWORKS if n[0] in args.networks]

    import sumo
    sumo_home = sumo.SUMO_HOME
    version = subprocess.run([Path(sumo_home) / "bin" / "sumo", "--version"], check=True,
                             capture_output=True, text=True).stdout.splitlines()[0]
    out = args.out.resolve()
    for sub in ["nets", "scenarios", "pairs", "work"]:
        if sub != "nets":
            shutil.rmtree(out / sub, ignore_errors=True)
        (out / sub).mkdir(parents=True, exist_ok=True)
    for split in ["train", "valid", "test"]:
        (out / "scenarios" / split).mkdir(parents=True, exist_ok=True)
        (out / "pairs" / split).mkdir(parents=True, exist_ok=True)

    jobs = []
    for name, split, gen in networks:
        net = out / "nets" / f"{name}.net.xml"
        run([Path(sumo_home) / "bin" / "netgenerate", *gen, *COMMON_NET, "-o", net])
        seeds = args.seeds if split == "train" else args.eval_seeds
        base = {"train": 100, "valid": 200, "test": 300}[split]
        jobs += [(net, name, base + s, split) for s in range(seeds)]

    with ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(simulate, sumo_home, args.jam, net, out / "work", name, seed,
                               args.sim_s, args.stride_s, split, out)
                   for net, name, seed, split in jobs]
        for f in futures:
            print(f.result(), flush=True)
    shutil.rmtree(out / "work")
    counts = {s: len(list((out / "pairs" / s).glob("*.npz"))) for s in ["train", "valid", "test"]}
    manifest = {
        "sumo": version,
        "networks": [{"name": n, "split": s, "netgenerate": g + COMMON_NET} for n, s, g in networks],
        "seeds": args.seeds, "eval_seeds": args.eval_seeds, "sim_s": args.sim_s,
        "stride_s": args.stride_s, "pairs": counts,
    }
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    print(json.dumps(counts))


if __name__ == "__main__":
    main()
