#!/usr/bin/env python3
"""Writes BENCHMARKS.md from the Google Benchmark JSON files of tests/perf/run.sh.

Every figure is the median over the repetitions (the single run with
--quick) of CPU time, so that a loaded machine shows what one core does. A
figure that misses its target gets a callgrind profile (top functions by
self cost) unless --quick.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time


def load(work, bench):
    path = os.path.join(work, bench + ".json")
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError):
        return {}, {}
    by_name = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") != "median":
                continue
            by_name[b["run_name"]] = b
        else:
            by_name.setdefault(b.get("run_name", b["name"]), b)
    return by_name, data.get("context", {})


def fmt(value, digits=3):
    if value is None:
        return "missing"
    if value >= 1e6:
        return f"{value / 1e6:.{digits}g} M"
    if value >= 100:
        return f"{value:,.0f}"
    return f"{value:.{digits}g}"


class Table:
    def __init__(self):
        self.rows = []
        self.misses = []  # (figure, binary, filter)

    def add(self, figure, value, baseline, unit, target, lower_is_better, command,
            profile=None, baseline_missing=False, baseline_command=None):
        """One row; ratio = how many times better than the baseline.

        baseline_missing: a baseline that should be there and is not says
        "missing" rather than "—"; baseline_command: how to measure the
        baseline, when another program does, after the command.
        """
        ratio = "—"
        if value is not None and baseline is not None and value > 0 and baseline > 0:
            ratio = f"{(baseline / value if lower_is_better else value / baseline):.2f}×"
        met = "—"
        if target is not None:
            if value is None:
                met = "missing"
            else:
                ok = value <= target if lower_is_better else value >= target
                met = "yes" if ok else "**no**"
                if not ok and profile:
                    self.misses.append((figure, *profile))
        target_text = "—" if target is None else (
            ("≤ " if lower_is_better else "≥ ") + fmt(target) + " " + unit)
        baseline_text = fmt(baseline) + " " + unit if baseline is not None else (
            "missing" if baseline_missing else "—")
        command_text = f"`{command}`" + (f"; baseline: `{baseline_command}`"
                                         if baseline_command else "")
        self.rows.append(
            f"| {figure} | {fmt(value)} {unit if value is not None else ''} | "
            f"{baseline_text} | {ratio} | {target_text} | {met} | {command_text} |")


def load_node_rates(work):
    """node-mavlink's rates from tests/perf/mavlink_node_rate.js, one JSON line
    per run in mavlink_node.jsonl: (median per key over the runs, the runs)."""
    runs = []
    try:
        with open(os.path.join(work, "mavlink_node.jsonl")) as f:
            for line in f:
                try:
                    j = json.loads(line)
                except ValueError:
                    continue
                if isinstance(j, dict):
                    runs.append(j)
    except OSError:
        pass

    def median(key):
        values = sorted(r[key] for r in runs if isinstance(r.get(key), (int, float)))
        if not values:
            return None
        mid = len(values) // 2
        return values[mid] if len(values) % 2 else (values[mid - 1] + values[mid]) / 2

    keys = {k for r in runs for k in r if isinstance(r[k], (int, float))}
    return {k: median(k) for k in keys}, runs


def value_of(runs, name, key):
    b = runs.get(name)
    if b is None:
        return None
    if key in ("cpu_time", "real_time"):
        return b[key]
    return b.get(key)


def profile(binary, bench_filter, work):
    """Top functions by self cost of one benchmark under callgrind."""
    out_file = os.path.join(work, "callgrind." + re.sub(r"\W", "_", bench_filter))
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out_file}", binary,
           f"--benchmark_filter=^{bench_filter}$", "--benchmark_min_time=0.2",
           "--benchmark_repetitions=1"]
    try:
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600,
                       check=True)
        text = subprocess.run(["callgrind_annotate", out_file], capture_output=True,
                              text=True, check=True).stdout
    except (OSError, subprocess.SubprocessError) as e:
        return [f"(profile failed: {e})"]
    top = []
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\(\s*([\d.]+)%\)\s+(.*)$", line)
        if not m or "PROGRAM TOTALS" in line:
            continue
        name = m.group(3)
        name = re.sub(r"^\S*/", "", name.split(" [")[0])  # drop the file path and object
        if len(name) > 110:
            name = name[:107] + "..."
        top.append(f"{m.group(2)}% `{name}`")
        if len(top) == 6:
            break
    return top or ["(no functions in the profile)"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--work", required=True)
    p.add_argument("--bin", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--quick", type=int, default=0)
    p.add_argument("--started", type=int, required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    rel_bin = os.path.relpath(a.bin, a.root)
    t = Table()

    def versus(runs, binary, name, baseline, figure, unit, target, lower_is_better, bench_filter,
               key="cpu_time"):
        """One row: benchmark `name` of `binary` against `baseline` beside it, profiled on a miss."""
        t.add(figure, value_of(runs, name, key), value_of(runs, baseline, key), unit, target,
              lower_is_better, f"{rel_bin}/{binary} --benchmark_filter='{bench_filter}'",
              (f"{a.bin}/{binary}", name))

    law, context = load(a.work, "avoidance_bench")
    law_bin = f"{a.bin}/avoidance_bench"
    for layout, label in (("AllActive", "all inside r_a"), ("Sparse", "most outside r_a")):
        for n in (1, 10, 100, 1000):
            name = f"BM_Command{layout}/{n}"
            v = value_of(law, name, "per_obstacle")
            base = value_of(law, f"BM_Reference{layout}/{n}", "per_obstacle")
            t.add(f"law, {n} obstacle{'s' if n > 1 else ''} ({label}), per obstacle",
                  None if v is None else v * 1e9, None if base is None else base * 1e9, "ns",
                  10.0, True, f"{rel_bin}/avoidance_bench --benchmark_filter='{name}$'",
                  (law_bin, name))

    fixed = value_of(law, "BM_CommandFixedCost/0", "cpu_time")
    t.add("law, the fixed cost of one command (no obstacle: both saturations and the checks)",
          fixed, None, "ns", None, True,
          f"{rel_bin}/avoidance_bench --benchmark_filter='BM_CommandFixedCost'")
    one = value_of(law, "BM_CommandAllActive/1", "cpu_time")
    t.add("law, 1 obstacle (inside r_a): its own cost, the command less the fixed cost",
          None if one is None or fixed is None else one - fixed, None, "ns", None, True,
          f"{rel_bin}/avoidance_bench --benchmark_filter='BM_Command[FA]'")

    sim, _ = load(a.work, "sim_bench")
    # Issue 26's targets: the super conflict at 8 M; the generated airspaces
    # against RVO2 (2x its rate) are step_vs_rvo2.sh's rows.
    for n, bench, target in ((41, "BM_SuperConflict", 8e6), (1000, "BM_GeneratedStep", None),
                             (10000, "BM_GeneratedStep", None)):
        what = "super conflict" if n == 41 else "generated, 1 per ha, +10% obstacles"
        versus(sim, "sim_bench", f"{bench}/vehicles:{n}/grid:1", f"{bench}/vehicles:{n}/grid:0",
               f"simulation, {n:,} vehicles ({what}), grid vs brute force", "agent-steps/s",
               target, False, f"{bench}/vehicles:{n}/", key="agent_steps")

    mon, _ = load(a.work, "monitor_bench")
    for n in (1000, 10000, 20000):
        versus(mon, "monitor_bench", f"BM_MonitorCycleGrid/{n}", f"BM_MonitorCycleBruteForce/{n}",
               f"monitor cycle, {n:,} objects, grid vs brute force", "ms",
               25.0 if n == 20000 else None, True, f"/{n}$")
    # With altitudes, 200 of the tracks manned aircraft judged by DO-365B,
    # against the same cycle in the plane (the row above's grid figure).
    versus(mon, "monitor_bench", "BM_MonitorCycleLayersDo365b/20000", "BM_MonitorCycleGrid/20000",
           "monitor cycle, 20,000 objects on layers, 200 manned aircraft by DO-365B, vs the plane",
           "ms", 30.0, True, "Grid/20000$|LayersDo365b")

    hist, _ = load(a.work, "history_bench")
    versus(hist, "history_bench", "BM_HistoryHourWindow", "BM_HistoryHourWindowNoIndex",
           "alert history, 1,000,000 events: a one-hour window, limit 1,000, as JSON, vs no index",
           "ms", 50.0, True, "HourWindow", key="real_time")

    rec, _ = load(a.work, "record_bench")
    versus(rec, "record_bench", "BM_OpenSeekAndNext", "BM_FullScan/iterations:3",
           "recording of one hour (1.44 M entries): open, seek and read one entry, vs a full scan",
           "ms", 1000.0, True, "OpenSeekAndNext|FullScan", key="real_time")

    trk, _ = load(a.work, "tracking_bench")
    for n, side, target in ((100, 6000, None), (1000, 19000, 1e5), (1000, 1900, None)):
        name = f"BM_TrackerUpdate/{n}/{side}"
        t.add(f"tracker, {n:,} targets in {side / 1000:g} km square, {n // 10} false plots/scan",
              value_of(trk, name, "plots"), None, "plots/s", target, False,
              f"{rel_bin}/tracking_bench --benchmark_filter='{name}$'",
              (f"{a.bin}/tracking_bench", name))

    mav, _ = load(a.work, "mavlink_bench")
    node, node_runs = load_node_rates(a.work)
    peer = os.path.relpath(os.path.join(os.path.dirname(a.bin), "mavlink-peer"), a.root)
    node_seconds = node.get("seconds")
    node_command = (f"node tests/perf/mavlink_node_rate.js {peer}"
                    + (f" {node_seconds:g}" if node_seconds else ""))
    node_version = node_runs[0].get("node_mavlink", "?") if node_runs else None
    node_label = f"node-mavlink {node_version}" if node_version else "node-mavlink"
    mavlink_rows = (
        ("BM_EncodeSetPositionTargetLocalNed", "MAVLink encode, SET_POSITION_TARGET_LOCAL_NED",
         "encode_set_position_target_local_ned"),
        ("BM_ParseLocalPositionNedStream", "MAVLink parse, LOCAL_POSITION_NED byte stream",
         "decode_local_position_ned"))
    for name, figure, node_key in mavlink_rows:
        # Per second of CPU time, like Google Benchmark's rate counters; an
        # older mavlink_node_rate.js gave the wall-clock rate only.
        baseline = node.get(node_key + "_frames_per_cpu_s", node.get(node_key + "_frames_per_s"))
        t.add(f"{figure}, ours vs {node_label} (npm)", value_of(mav, name, "frames"), baseline,
              "frames/s", 5e6, False, f"{rel_bin}/mavlink_bench --benchmark_filter='{name}$'",
              (f"{a.bin}/mavlink_bench", name), baseline_missing=True,
              baseline_command=node_command)
    if node_runs:
        wall = "; ".join(
            f"{what} {fmt(node.get(key + '_frames_per_s'))}" for key, what in (
                ("encode_set_position_target_local_ned", "encode"),
                ("decode_local_position_ned", "parse")))
        mavlink_note = (
            f"MAVLink: ours is `wellclear::mavlink::Encode` and `mavlink::Parser` "
            f"(`tests/perf/mavlink_bench.cpp`, frames per second of CPU time); the baseline is "
            f"{node_label} on node {node_runs[0].get('node', '?')} doing the same "
            "(`tests/perf/mavlink_node_rate.js`: `MavLinkProtocolV2.serialize` of the set-point; "
            "the same 10,000 LOCAL_POSITION_NED frames in 4 KiB chunks through "
            "`MavLinkPacketSplitter` → `MavLinkPacketParser` → `protocol.data`), run right "
            f"after mavlink_bench: the median of {len(node_runs)} run"
            f"{'s' if len(node_runs) > 1 else ''} of {node_seconds:g} s, frames per second of "
            "the node process's CPU time (its garbage collector's threads included); per second "
            f"of wall-clock time: {wall} frames/s. The ratio is how many times faster ours is.")
    else:
        mavlink_note = (
            "MAVLink: node-mavlink's rate (the baseline) is missing: "
            "`tests/mavlink/peer/setup.sh` could not install it (npm registry unreachable, or "
            "no node/npm) or `tests/perf/mavlink_node_rate.js` failed; see run.sh's log.")

    fds, _ = load(a.work, "feeds_bench")
    for name, figure, target in (
            ("BM_BeastModeSDecode", "Beast + Mode S decoding, 200 aircraft (position, velocity, "
             "identification)", 1e6),
            ("BM_SbsDecode", "SBS-1 decoding, the same traffic as MSG 3 and MSG 4 lines", None),
            ("BM_AsterixCat048Decode", "ASTERIX CAT048 decoding, records of 25-record datagrams",
             1e6)):
        t.add(figure, value_of(fds, name, "frames"), None, "frames/s", target, False,
              f"{rel_bin}/feeds_bench --benchmark_filter='{name}$'",
              (f"{a.bin}/feeds_bench", name))

    agent, _ = load(a.work, "agent_bench")
    for n in (10, 100, 1000):
        versus(agent, "agent_bench", f"BM_AgentTick/tracks:{n}/grid:1",
               f"BM_AgentTick/tracks:{n}/grid:0",
               f"agent tick, {n:,} tracks (the velocities of the tick before), parallel ones "
               "grouped with the grid vs every pair", "µs",
               20.0 if n == 1000 else None, True, f"BM_AgentTick/tracks:{n}/")
        t.add(f"agent tick, {n:,} tracks, combining off",
              value_of(agent, f"BM_AgentTick/tracks:{n}/grid:-1", "cpu_time"), None, "µs", None,
              True, f"{rel_bin}/agent_bench --benchmark_filter='BM_AgentTick/tracks:{n}/grid:-1'")
        t.add(f"agent tick with DDS take, {n:,} tracks",
              value_of(agent, f"BM_AgentTickWithDdsTake/{n}", "cpu_time"), None, "µs", None,
              True, f"{rel_bin}/agent_bench --benchmark_filter='BM_AgentTickWithDdsTake/{n}$'")
    t.add("agent tick, 1,000 tracks, every velocity new since the tick before (no parallel "
          "pairs to reuse: a tracker that updated every track between two ticks)",
          value_of(agent, "BM_AgentTickFreshTracks/tracks:1000", "cpu_time"), None, "µs", 20.0,
          True, f"{rel_bin}/agent_bench --benchmark_filter='BM_AgentTickFreshTracks'",
          (f"{a.bin}/agent_bench", "BM_AgentTickFreshTracks"))
    t.add("agent take + conversion + OnTrack per sample, 1,000 tracks through DDS (no tick)",
          value_of(agent, "BM_AgentTakePerSample/1000", "per_sample_us"), None, "µs", 0.2, True,
          f"{rel_bin}/agent_bench --benchmark_filter='BM_AgentTakePerSample/1000$'",
          (f"{a.bin}/agent_bench", "BM_AgentTakePerSample/1000$"))
    for name, figure in (
            ("BM_CycloneTakePerSample", "Cyclone's dds_take alone into reused samples, no "
             "conversion (the reader's path for types cdr.hpp does not decode), per sample"),
            ("BM_ReaderTakePerSample", "of which the reader: dds_takecdr + decoding + validation "
             "(bus::Reader::TakeAll, no OnTrack), per sample"),
            ("BM_CdrTakePerSample", "Cyclone's dds_takecdr (serialised samples, not "
             "deserialised: the floor of any take), per sample")):
        t.add(figure, value_of(agent, f"{name}/1000", "per_sample_us"), None, "µs", None, True,
              f"{rel_bin}/agent_bench --benchmark_filter='{name}/1000$'")

    profiles = []
    if not a.quick:
        for figure, binary, bench_filter in t.misses:
            print(f"[perf] callgrind: {bench_filter}", file=sys.stderr, flush=True)
            profiles.append((figure, bench_filter, profile(binary, bench_filter, a.work)))

    def read(name):
        try:
            with open(os.path.join(a.work, name)) as f:
                return f.read().strip()
        except OSError:
            return ""

    describe = subprocess.run(["git", "-C", a.root, "describe", "--always", "--dirty"],
                              capture_output=True, text=True).stdout.strip() or "unknown"
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load_avg = " ".join(f"{x:.2f}" for x in os.getloadavg())
    wall = int(time.time()) - a.started
    header = "| figure | value | baseline | ratio | target | met? | command |\n|---|---|---|---|---|---|---|"
    lines = [
        "# Benchmarks",
        "",
        "Written by `tests/perf/run.sh" + (" --quick" if a.quick else "") +
        "` (issue 11); do not edit by hand. Every figure was measured in the same run on this "
        "machine. Values are the median of 3 repetitions (1 with `--quick`) of CPU time per "
        "iteration, one core; the baseline is the unoptimised or brute-force variant measured "
        "beside it, and the ratio says how many times better the value is.",
        "",
        f"- machine: {os.cpu_count()} CPUs (`nproc`), {cpu}, {platform.machine()}, load average "
        f"at the end {load_avg}",
        f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; `git describe`: "
        f"`{describe}`; binaries: `{rel_bin}` (preset release, RelWithDebInfo)",
        f"- Google Benchmark's own view of the machine: {context.get('num_cpus', '?')} CPUs at "
        f"{context.get('mhz_per_cpu', '?')} MHz, library build `{context.get('library_build_type', '?')}`",
        f"- whole run (build, benchmarks, system scripts, profiles): {wall} s",
        "",
        "## Maths and services, one process",
        "",
        header,
        *t.rows,
        "",
        "Law: `BM_Command*` is `avoidance::ComputeCommand`; the baseline `BM_Reference*` is the "
        "law as it was before the fused loop (`tests/avoidance/law_reference.hpp`, held equal "
        "within 1e-12 by `avoidance_law_speed_test`), compiled out of line like the library "
        "(`tests/perf/law_reference_call.cpp`). Repetitions ran in random order, each value "
        "interleaved with its baseline. Simulation: `NeighbourSearch::kGrid` "
        "against `kBruteForce` (equal runs, `sim_neighbour_search_test`). Monitor: "
        "`PairSearch::kGrid` against `kBruteForce`. Agent: `AgentCore::OnTrack` × N + `Tick`, "
        "grouping parallel tracks with `PointGrid` against trying every pair "
        "(`CombineParams::use_grid`; equal groups, `combine_test`). The law's 1-obstacle "
        "figure is mostly the fixed cost of a command (two saturations: a square root and a "
        "division each), which no number of obstacles shares out at n = 1; the obstacle's own "
        "cost is the row after the fixed cost.",
        "",
        mavlink_note,
        "",
    ]
    system_rows = read("system.rows")
    lines += ["## System: several processes over DDS (loopback); the simulator against RVO2", ""]
    if system_rows:
        lines += [header, system_rows, ""]
        notes = read("system.notes")
        if notes:
            lines += [notes, ""]
    else:
        lines += ["Not measured: none of `tests/perf/mavlink_setpoints.sh`, "
                  "`tests/perf/e2e_latency.sh` and `tests/perf/many_agents.sh` was there and "
                  "executable.", ""]
    lines += ["## Figures that miss their target", ""]
    if not t.misses:
        lines += ["None.", ""]
    elif a.quick:
        lines += ["Not profiled (`--quick`): " + "; ".join(m[0] for m in t.misses) + ".", ""]
    else:
        lines += ["Each with the top functions by self cost under `valgrind --tool=callgrind` "
                  "(the benchmark alone, `--benchmark_min_time=0.2`; the set-up of the benchmark is in the profile too).", ""]
        for figure, bench_filter, top in profiles:
            lines += [f"- **{figure}** (`{bench_filter}`): " + "; ".join(top)]
        lines += [""]
    with open(a.out, "w") as f:
        f.write("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
