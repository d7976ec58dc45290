#!/usr/bin/python3
"""Reduce one bench/run_all.sh run into the summary table (issue 9, "Benchmarks").

Input: a run directory with one Google Benchmark JSON file per executable (<exe>.json), the
phases file (phases.tsv: "<exe> <start epoch s> <end epoch s>"), the load samples (load.log:
"<epoch s> <1-min load average>") and, for the whole-experiment figure, experiments.tsv
("<fidelity> <wall s> <summary.json path>").

Output (stdout): a Markdown table, one row per figure: figure, value, unit, peer or floor, the
peer's value, ratio = value / peer, the 1-min load average (min-max) while the figure's program
ran, and a note; then the Ceres comparison table (every contender, every case). Every ratio is
computed from numbers measured in the same run (most of them in the same benchmark iteration).

Only the Python standard library. `--self-test` checks the reduction on a synthetic run.
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile

# ceres_bench cases: benchmark suffix, description.
CERES_CASES = (("Tx200_120", "paper_tx200, 120 poses"), ("Tx200_1500", "paper_tx200, 1500 poses"),
               ("Irb120", "IRB120 real, 700 poses"))

# A value source: (exe, benchmark-name regex, field, scale). field is "real_s" / "cpu_s" (the
# benchmark's time per iteration in seconds) or a counter name; scale converts to the unit.
# A peer may also be ("const", number) (a target) or ("exp", fidelity|"sum") (experiments).
FIGURES = [
    # --- removal --------------------------------------------------------------------------
    dict(figure="removal engine B, mid-size case (warm)", unit="s",
         value=("removal_bench", r"BM_MidSizeSideBySide\b", "B_s", 1.0),
         peer="engine A (exact), same case, same iteration",
         peer_value=("removal_bench", r"BM_MidSizeSideBySide\b", "A_s", 1.0),
         note="A/B = {A_over_B:.1f}x (target >= 20x); removal rms difference {diff_rel:.2%}"),
    dict(figure="removal engine B, mid-size case (cold: planning, fresh pages)", unit="s",
         value=("removal_bench", r"BM_MidSizeSideBySide\b", "B_cold_s", 1.0),
         peer="engine A (exact), cold",
         peer_value=("removal_bench", r"BM_MidSizeSideBySide\b", "A_cold_s", 1.0),
         note="A/B = {A_over_B_cold:.1f}x"),
    dict(figure="removal Exp I group, engine B (exp1.toml, 4 lines/slice)", unit="s",
         value=("removal_bench", r"BM_ExperimentIGroup_EngineB/0/4\b", "real_s", 1.0),
         peer="target", peer_value=("const", 10.0),
         note="{dwell_points:.0f} dwell points, {ffts:.0f} FFTs, final rms {final_rms_nm:.2f} nm"),
    dict(figure="removal Exp I group, engine B (8 lines/slice, the default)", unit="s",
         value=("removal_bench", r"BM_ExperimentIGroup_EngineB/0/8\b", "real_s", 1.0),
         peer="4 lines/slice, same run",
         peer_value=("removal_bench", r"BM_ExperimentIGroup_EngineB/0/4\b", "real_s", 1.0),
         note="final rms {final_rms_nm:.2f} nm"),
    # --- FFT convolution vs raw FFTW ---------------------------------------------------------
    dict(figure="removal FFT convolution: plate filter h_u = T*h, FFTW_ESTIMATE", unit="ms",
         value=("removal_bench", r"BM_PlateFilterVsFftw/0\b", "ours_ms", 1.0),
         peer="raw r2c + c2r, same size and flags, plans made once",
         peer_value=("removal_bench", r"BM_PlateFilterVsFftw/0\b", "floor_ms", 1.0),
         note="canvas {canvas_px:.0f} px; CPU ratio {cpu_ratio:.2f}"),
    dict(figure="removal FFT convolution: plate filter, FFTW_MEASURE", unit="ms",
         value=("removal_bench", r"BM_PlateFilterVsFftw/1\b", "ours_ms", 1.0),
         peer="raw r2c + c2r, same size and flags, plans made once",
         peer_value=("removal_bench", r"BM_PlateFilterVsFftw/1\b", "floor_ms", 1.0),
         note="CPU ratio {cpu_ratio:.2f}"),
    dict(figure="metrology FFT convolution: band-pass 1-10 mm, 2048^2", unit="ms",
         value=("metrology_bench", r"BM_BandpassVsFftw2048\b", "ours_ms", 1.0),
         peer="raw r2c + c2r 2048^2, FFTW_MEASURE, plans made once",
         peer_value=("metrology_bench", r"BM_BandpassVsFftw2048\b", "floor_ms", 1.0),
         note="CPU ratio {cpu_ratio:.2f}"),
    # --- metrology ----------------------------------------------------------------------------
    dict(figure="metrology band-pass + PV/rms + 1-D PSD, 2048^2", unit="ms",
         value=("metrology_bench", r"BM_BandpassStatsPsd2048\b", "ours_ms", 1.0),
         peer="raw r2c + c2r 2048^2 (floor), same iteration",
         peer_value=("metrology_bench", r"BM_BandpassStatsPsd2048\b", "floor_ms", 1.0),
         note="target ratio <= 1.5 (issue 19), < 500 ms; PSD inside the aperture; CPU ratio {cpu_ratio:.2f}"),
    # --- calibration vs Ceres (details in the second table) -----------------------------------
    *[dict(figure=f"{who} on {case}", unit="ms (CPU)",
           value=("ceres_bench", rf"BM_CeresVsOurs_{bm}\b", f"{key}_cpu_ms", 1.0),
           peer="Ceres LM, DENSE_QR, our stopping rule (matched), same problem",
           peer_value=("ceres_bench", rf"BM_CeresVsOurs_{bm}\b", "ceres_qr_matched_cpu_ms", 1.0),
           note=("F/F_ref - 1: ours {" + key + "_dF_rel:.1e}, Ceres {ceres_qr_matched_dF_rel:.1e}"
                 "; iterations {" + key + "_iter:.0f} vs {ceres_qr_matched_iter:.0f}; "
                 "vs tight Ceres {" + key + "_cpu_ratio:.2f}"))
       for bm, case in CERES_CASES
       for key, who in (("lm", "our LM"), ("cilm", "our CILM"))],
    # --- the whole experiment ----------------------------------------------------------------
    dict(figure="`smoothsim experiment run all`, default fidelity (wall)", unit="s",
         value=("exp", "default"), peer="sum of the per-experiment times in its summary.json",
         peer_value=("exp", "default_sum"), note="ratio - 1 = config, HDF5, report outside"),
    dict(figure="`smoothsim experiment run all`, default fidelity (wall)", unit="s",
         value=("exp", "default"), peer="`--quick` run, same binary, same run",
         peer_value=("exp", "quick"), note=""),
    # --- kinematics, toolpath, calibration (the earlier figures) ------------------------------
    dict(figure="kinematics positionParameterJacobian (3x39, analytic)", unit="us (CPU)",
         value=("kinematics_bench", r"BM_PositionParameterJacobian\b", "cpu_s", 1e6),
         peer="central differences (78 FKs)",
         peer_value=("kinematics_bench", r"BM_PositionParameterJacobianFiniteDifference\b",
                     "cpu_s", 1e6), note=""),
    dict(figure="kinematics toolPose (full FK)", unit="us (CPU)",
         value=("kinematics_bench", r"BM_ToolPose\b", "cpu_s", 1e6),
         peer="toolPosition (position only)",
         peer_value=("kinematics_bench", r"BM_ToolPosition\b", "cpu_s", 1e6), note=""),
    dict(figure="kinematics inverseKinematics, numeric (perturbed TX200)", unit="us (CPU)",
         value=("kinematics_bench", r"BM_InverseKinematicsNumeric\b", "cpu_s", 1e6),
         peer="closed form (nominal TX200)",
         peer_value=("kinematics_bench", r"BM_InverseKinematicsClosedForm\b", "cpu_s", 1e6),
         note=""),
    dict(figure="toolpath execution before compensation, per point", unit="us (CPU)",
         value=("toolpath_bench", r"BM_ExecuteExpI_BC\b", "cpu_s_per_point", 1e6),
         peer="floor: nominal closed-form IK along the path",
         peer_value=("toolpath_bench", r"BM_IkPerPoint_Nominal\b", "cpu_s", 1e6),
         note="{points:.0f} dwell points"),
    dict(figure="toolpath compensated execution, per point", unit="us (CPU)",
         value=("toolpath_bench", r"BM_ExecuteExpI_Compensated\b", "cpu_s_per_point", 1e6),
         peer="floor: nominal IK + perturbed-model IK per point",
         peer_value=("toolpath_bench", r"BM_IkPerPoint_(Nominal|Perturbed)\b", "cpu_s_sum", 1e6),
         note=""),
    dict(figure="calibration LM solve, 120 samples", unit="ms (CPU)",
         value=("calibration_bench", r"BM_SolveLm120\b", "cpu_s", 1e3),
         peer="floor: one objective evaluation (120 FK)",
         peer_value=("calibration_bench", r"BM_Objective120\b", "cpu_s", 1e3),
         note="ratio = solve in objective evaluations; target < 20 ms"),
    dict(figure="calibration CILM solve, 120 samples", unit="ms (CPU)",
         value=("calibration_bench", r"BM_SolveCilm120\b", "cpu_s", 1e3),
         peer="floor: one objective evaluation",
         peer_value=("calibration_bench", r"BM_Objective120\b", "cpu_s", 1e3),
         note="target < 20 ms"),
    dict(figure="calibration Jacobian (120 x 3 x 21)", unit="ms (CPU)",
         value=("calibration_bench", r"BM_Jacobian120\b", "cpu_s", 1e3),
         peer="one objective evaluation",
         peer_value=("calibration_bench", r"BM_Objective120\b", "cpu_s", 1e3), note=""),
    dict(figure="calibration comparison, 10 cases x 6 methods", unit="s",
         value=("calibration_bench", r"BM_FullComparison\b", "real_s", 1.0),
         peer="target", peer_value=("const", 60.0), note="CILM test RMSE {cilm_rmse_mm:.4f} mm"),
]

CERES_CONTENDERS = (
    ("ceres_qr", "Ceres LM, DENSE_QR, tight (reference)"),
    ("ceres_qr_matched", "Ceres LM, DENSE_QR, our stopping rule"),
    ("ceres_qr_default_tol", "Ceres LM, DENSE_QR, default tolerances"),
    ("ceres_cholesky", "Ceres LM, DENSE_NORMAL_CHOLESKY, tight"),
    ("ceres_qr_per_pose", "Ceres LM, DENSE_QR, per-pose blocks, tight"),
    ("lm", "our LM (defaults)"), ("lm_tight", "our LM, tight"), ("ilm", "our ILM (defaults)"),
    ("cilm", "our CILM (defaults)"), ("cilm_tight", "our CILM, tight"))

TIME_SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


class Run:
    """One run directory: benchmark entries per executable, phases, load samples, experiments."""

    def __init__(self, directory):
        self.dir = directory
        self.benchmarks = {}
        for f in sorted(os.listdir(directory)):
            if f.endswith("_bench.json"):
                with open(os.path.join(directory, f)) as fh:
                    self.benchmarks[f[:-5]] = json.load(fh).get("benchmarks", [])
        self.phases = {}
        path = os.path.join(directory, "phases.tsv")
        if os.path.exists(path):
            for line in open(path):
                parts = line.split()
                if len(parts) == 3:
                    self.phases[parts[0]] = (float(parts[1]), float(parts[2]))
        self.load = []
        path = os.path.join(directory, "load.log")
        if os.path.exists(path):
            for line in open(path):
                parts = line.split()
                if len(parts) == 2:
                    self.load.append((float(parts[0]), float(parts[1])))
        self.experiments = {}
        path = os.path.join(directory, "experiments.tsv")
        if os.path.exists(path):
            for line in open(path):
                parts = line.split("\t")
                if len(parts) == 3:
                    self.experiments[parts[0]] = (float(parts[1]), parts[2].strip())

    def entries(self, exe, pattern):
        rx = re.compile("^" + pattern)
        return [b for b in self.benchmarks.get(exe, [])
                if rx.match(b.get("name", "")) and b.get("run_type", "iteration") == "iteration"]

    def entry(self, exe, pattern):
        found = self.entries(exe, pattern)
        if not found or found[0].get("error_occurred"):
            return None
        return found[0]

    def field(self, exe, pattern, field):
        """A benchmark's field in SI (seconds for times), or None when it was not run."""
        if field == "cpu_s_sum":  # the sum over every match (floors added together)
            found = [self.field_of(b, "cpu_s") for b in self.entries(exe, pattern)]
            return sum(found) if found and None not in found else None
        b = self.entry(exe, pattern)
        return None if b is None else self.field_of(b, field)

    @staticmethod
    def field_of(b, field):
        scale = TIME_SCALE[b.get("time_unit", "ns")]
        if field == "real_s":
            return b["real_time"] * scale
        if field == "cpu_s":
            return b["cpu_time"] * scale
        if field == "cpu_s_per_point":
            return b["cpu_time"] * scale / b["points"]
        v = b.get(field)
        return None if v is None else float(v)

    def experiment(self, which):
        if which == "default_sum":
            if "default" not in self.experiments:
                return None
            with open(self.experiments["default"][1]) as fh:
                summary = json.load(fh)
            return sum(e["time_s"] for e in summary["experiments"])
        return self.experiments[which][0] if which in self.experiments else None

    def load_during(self, exe):
        if exe not in self.phases:
            return ""
        t0, t1 = self.phases[exe]
        # the samples inside the phase, plus the last one before it (the load at the start)
        inside = [l for t, l in self.load if t0 <= t <= t1]
        before = [l for t, l in self.load if t < t0]
        samples = inside + before[-1:]
        if not samples:
            return ""
        return f"{min(samples):.1f}-{max(samples):.1f}"


def value_of(run, source):
    kind = source[0]
    if kind == "const":
        return source[1]
    if kind == "exp":
        return run.experiment(source[1])
    exe, pattern, field, scale = source
    v = run.field(exe, pattern, field)
    return None if v is None else v * scale


def fmt_number(v):
    if v is None:
        return "-"
    if v == 0 or not math.isfinite(v):
        return f"{v:g}"
    a = abs(v)
    if a >= 100:
        return f"{v:.0f}"
    if a >= 10:
        return f"{v:.1f}"
    if a >= 0.01:
        return f"{v:.3g}"
    return f"{v:.2e}"


def rows(run):
    out = []
    for f in FIGURES:
        value = value_of(run, f["value"])
        peer = value_of(run, f["peer_value"])
        ratio = value / peer if value is not None and peer not in (None, 0) else None
        src = f["value"]
        exe = src[0] if src[0] not in ("const", "exp") else ("experiment_default" if src[0] == "exp" else "")
        note = ""
        if value is not None and f["note"]:
            entry = run.entry(src[0], src[1]) if src[0] not in ("const", "exp") else {}
            try:
                note = f["note"].format(**(entry or {}))
            except (KeyError, ValueError):
                note = ""
        out.append(dict(figure=f["figure"], value=value, unit=f["unit"], peer=f["peer"],
                        peer_value=peer, ratio=ratio, load=run.load_during(exe), note=note))
    return out


def markdown(run):
    lines = ["| figure | value | unit | peer / floor | peer value | ratio | load | note |",
             "|---|---:|---|---|---:|---:|---|---|"]
    for r in rows(run):
        ratio = "-" if r["ratio"] is None else f"{r['ratio']:.3g}"
        lines.append(f"| {r['figure']} | {fmt_number(r['value'])} | {r['unit']} | {r['peer']} | "
                     f"{fmt_number(r['peer_value'])} | {ratio} | {r['load']} | {r['note']} |")
    lines += ["", "Ceres comparison (same residual, analytic Jacobian, start, data; F = ½‖r‖²; "
              "times are medians of the rounds, thread CPU):", "",
              "| case | solver | F [m²] | F/F_ref − 1 | iterations (successful) | r / J evaluations | "
              "wall [ms] | CPU [ms] | CPU / Ceres ref |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for bm, case in CERES_CASES:
        b = run.entry("ceres_bench", rf"BM_CeresVsOurs_{bm}\b")
        if b is None:
            lines.append(f"| {case} | (not run) | | | | | | | |")
            continue
        for key, who in CERES_CONTENDERS:
            if f"{key}_F" not in b:
                continue
            lines.append(f"| {case} | {who} | {b[key + '_F']:.12e} | {b[key + '_dF_rel']:.1e} | "
                         f"{b[key + '_iter']:.0f} ({b[key + '_steps']:.0f}) | "
                         f"{b[key + '_residual_evals']:.0f} / {b[key + '_jacobian_evals']:.0f} | "
                         f"{b[key + '_ms']:.3g} | "
                         f"{b[key + '_cpu_ms']:.3g} | {b[key + '_cpu_ratio']:.3g} |")
    return "\n".join(lines)


def check(run, smoke):
    """Errors: a benchmark that failed, a non-finite figure; outside smoke runs a missing one."""
    errors = []
    for exe, entries in run.benchmarks.items():
        for b in entries:
            if b.get("error_occurred") and "not found" not in b.get("error_message", ""):
                errors.append(f"{exe}: {b['name']}: {b.get('error_message')}")
    for r in rows(run):
        if r["value"] is not None and not math.isfinite(r["value"]):
            errors.append(f"{r['figure']}: value {r['value']}")
        if not smoke and r["value"] is None and "IRB120" not in r["figure"]:
            errors.append(f"{r['figure']}: not measured")
    return errors


def self_test():
    """The reduction on a synthetic run: values, unit scaling, ratios, notes, load, experiments."""
    with tempfile.TemporaryDirectory() as d:
        def bench(exe, entries):
            with open(os.path.join(d, exe + ".json"), "w") as fh:
                json.dump({"context": {}, "benchmarks": entries}, fh)
        bench("removal_bench", [dict(name="BM_MidSizeSideBySide/iterations:1/real_time",
                                     run_type="iteration", real_time=7.0, cpu_time=6.0,
                                     time_unit="s", B_s=0.2, A_s=8.0, A_over_B=40.0,
                                     diff_rel=0.002, B_cold_s=0.3, A_cold_s=9.0,
                                     A_over_B_cold=30.0)])
        bench("kinematics_bench", [
            dict(name="BM_PositionParameterJacobian", run_type="iteration", real_time=600.0,
                 cpu_time=500.0, time_unit="ns"),
            dict(name="BM_PositionParameterJacobianFiniteDifference", run_type="iteration",
                 real_time=30000.0, cpu_time=25000.0, time_unit="ns")])
        summary = os.path.join(d, "summary.json")
        with open(summary, "w") as fh:
            json.dump({"experiments": [{"time_s": 10.0}, {"time_s": 5.0}]}, fh)
        with open(os.path.join(d, "experiments.tsv"), "w") as fh:
            fh.write(f"default\t20.0\t{summary}\nquick\t4.0\t{summary}\n")
        with open(os.path.join(d, "phases.tsv"), "w") as fh:
            fh.write("removal_bench 100 200\n")
        with open(os.path.join(d, "load.log"), "w") as fh:
            fh.write("95 1.5\n150 3.0\n190 2.0\n250 9.0\n")
        run = Run(d)
        by = {}
        for r in rows(run):
            by.setdefault(r["figure"], []).append(r)
        failures = []

        def expect(what, got, want):
            if got is None or abs(got - want) > 1e-12 * max(1.0, abs(want)):
                failures.append(f"{what}: got {got}, want {want}")
        warm = by["removal engine B, mid-size case (warm)"][0]
        expect("B/A ratio", warm["ratio"], 0.2 / 8.0)
        if warm["note"] != "A/B = 40.0x (target >= 20x); removal rms difference 0.20%":
            failures.append(f"note: {warm['note']!r}")
        if warm["load"] != "1.5-3.0":
            failures.append(f"load: {warm['load']!r}")
        jac = by["kinematics positionParameterJacobian (3x39, analytic)"][0]
        expect("Jacobian value [us]", jac["value"], 0.5)
        expect("Jacobian ratio", jac["ratio"], 500.0 / 25000.0)
        exp_rows = by["`smoothsim experiment run all`, default fidelity (wall)"]
        expect("experiment / sum", exp_rows[0]["ratio"], 20.0 / 15.0)
        expect("experiment / quick", exp_rows[1]["ratio"], 5.0)
        if by["removal engine B, mid-size case (cold: planning, fresh pages)"][0]["ratio"] is None:
            failures.append("cold ratio missing")
        if by["metrology band-pass + PV/rms + 1-D PSD, 2048^2"][0]["value"] is not None:
            failures.append("a figure that was not run has a value")
        if not check(run, smoke=False):
            failures.append("check() accepted a run with missing figures")
        if check(run, smoke=True):
            failures.append(f"check(smoke) rejected: {check(run, smoke=True)}")
        markdown(run)  # renders without error
    for f in failures:
        print("FAIL:", f)
    print("summarize.py self-test:", "FAILED" if failures else "passed")
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", nargs="?", help="directory written by bench/run_all.sh")
    ap.add_argument("--smoke", action="store_true",
                    help="smoke run: figures that were filtered out are not errors")
    ap.add_argument("--self-test", action="store_true", help="check the reduction and exit")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if not a.run_dir:
        ap.error("run_dir is required (or --self-test)")
    if not os.path.isdir(a.run_dir):
        print(f"summarize.py: {a.run_dir}: not a directory", file=sys.stderr)
        return 2
    run = Run(a.run_dir)
    if not run.benchmarks:
        print(f"summarize.py: {a.run_dir}: no <exe>_bench.json files", file=sys.stderr)
        return 2
    print(markdown(run))
    errors = check(run, a.smoke)
    for e in errors:
        print(f"summarize.py: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
