"""report.md: the table of the summary numbers (the metrics registry's report rows), the warnings and verdict lines,
the felt-profile section and the links to the figures found in figures/ (write_report_md)."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

from . import metrics, runfolder
from .figures import RUN_FIGURES, finite

_PAPER_CLAIMS = {
    "force": "Fig. 9: force reproduced, position not; 0.5 Hz not prominent in the FFT",
    "position": "Fig. 10: amplified position reproduced, force only partly",
    "sbc": "Fig. 11: both reproduced: x_m = 3 x_r, f_m = -3 f_r (phase 180 deg), peak at the surface frequency",
}


def bandwidth_warnings(summary: Mapping) -> list:
    """report.md's warnings where the surface frequency is above a bandwidth of the linear model (summary keys
    amplification.*): there the realised scales are the loop's, not the targets."""
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    f_s, out = g("surface_frequency_hz"), []
    if not finite(f_s):
        return out
    for key, what, target in (("amplification.force_bandwidth_hz", "force scale is not beta", "force_scale_target"),
                              ("amplification.bandwidth_hz", "position scale is not s_x", "position_scale_target")):
        bw = g(key)
        if finite(bw) and f_s > bw:
            out.append(f"**Warning**: {what} here: the surface frequency {metrics.fmt(f_s, 'Hz')} is above the "
                       f"linear model's {'force ' if 'force' in key else ''}bandwidth {metrics.fmt(bw, 'Hz')} "
                       f"(`{key}`), so the realised scale is the loop's response there, not the target "
                       f"{metrics.fmt(g(target))} (see `hapamp linear`).")
    return out


def perception_line(summary: Mapping) -> list:
    """report.md's perception verdict line (issue 16, docs/perception.md): both verdicts, margins and channels;
    empty when the summary has no perception keys."""
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    reason = g("perception.reason")
    if g("perception.direct.margin_db") is None and g("perception.amplified.margin_db") is None \
            and (reason is None or "the run lacks" in reason):  # no perception keys, or a partial record
        return []

    def one(case, perceivable, channel):
        m, least = g(f"perception.{case}.margin_db"), g(f"perception.{case}.margin_db_least_sensitive")
        if m is None:
            return "no data"
        word = "perceivable" if g(perceivable) else "not perceivable"
        return (f"{word} (margin {m:+.1f} dB against the most sensitive source, {least:+.1f} dB against the least; "
                f"channel {g(channel)})")
    scale = g("perception.min_position_scale")
    line = (f"**Perception**: directly {one('direct', 'perception.perceivable_direct', 'perception.direct.channel')}; "
            f"through the amplifier {one('amplified', 'perception.perceivable_amplified', 'perception.channel')}; "
            f"smallest common scale that makes it felt {metrics.fmt(scale)} (docs/perception.md).")
    if g("perception.reason"):
        line += f" No data: {g('perception.reason')}."
    return [line + "\n"]


def _height(dd: Mapping) -> str:
    """A found defect's height with its 1-sigma noise (height_sigma; absent in runs made before it)."""
    h, sig = dd.get("height"), dd.get("height_sigma")
    return metrics.fmt(h, "um", 1e6) if not finite(sig) else f"{h * 1e6:.3g} +- {sig * 1e6:.2g} um (1 sigma)"


def felt_report_lines(summary: Mapping) -> list:
    """report.md's section on what the hand feels: the ISO table (rows Ra ... Rdq; columns true, envelope,
    felt), the reproduction bandwidth next to the linear model's, and the defects table."""
    from .iso import PARAMETER_NAMES
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    units = {"Ra": ("um", 1e6), "Rq": ("um", 1e6), "Rz": ("um", 1e6), "RSm": ("mm", 1e3), "Rsk": ("", 1.0),
             "Rku": ("", 1.0), "Rdq": ("", 1.0)}
    lines = ["## What the hand feels", "",
             f"ISO 21920-2 parameters, one Gaussian filter (ISO 16610-21) of cutoff "
             f"{metrics.fmt(g('roughness_cutoff_m'), 'mm', 1e3)}" + (f" ({g('spatial.reason')})"
                                                                   if g("spatial.reason") else "") + ":", "",
             "| parameter | true surface | tip envelope | felt |", "| --- | --- | --- | --- |"]
    for p in PARAMETER_NAMES:
        unit, scale = units[p]
        lines.append(f"| {p} | " + " | ".join(metrics.fmt(g(f"{w}.iso.{p}"), unit, scale)
                                            for w in ("surface", "envelope", "felt")) + " |")
    bw, bw_q, lin = g("reproduction.bandwidth_hz"), g("reproduction.bandwidth_per_m"), g("amplification.bandwidth_hz")
    if finite(bw):
        rep = (f"{metrics.fmt(bw, 'Hz')} ({metrics.fmt(bw_q, 'cycles/mm', 1e-3)}; ended by "
               f"{g('reproduction.limited_by')})")
    else:
        rep = f"n/a ({g('reproduction.reason') or 'not computed'})"
    lines += ["", f"Reproduction bandwidth (measured, abs(felt / tip-centre locus) within +-3 dB where coherence >= 0.9): "
              f"{rep}; the linear model's amplification bandwidth: {metrics.fmt(lin, 'Hz')}.", ""]
    truth = g("defects.truth") or []
    found = g("defects.detected") or []
    if truth or found:
        lines += ["| defect | position | width | height | found at | found width | found height |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for t in truth:
            k = t.get("detected")
            dd = found[k] if isinstance(k, int) and k < len(found) else None
            where = ("not covered (outside the steady window)" if not t.get("covered")
                     else metrics.fmt(dd["position"], "mm", 1e3) if dd else "not found")
            why = t.get("reason")
            if why:
                where = (f"{where} ({why})" if dd is not None else why if why.startswith("not found")
                         else f"{where}: {why}")
            lines.append(f"| {t['kind']} | {metrics.fmt(t['position'], 'mm', 1e3)} | "
                         f"{metrics.fmt(t['width'], 'mm', 1e3)} | {metrics.fmt(t['height'], 'um', 1e6)} | {where} | "
                         + (f"{metrics.fmt(dd['width'], 'mm', 1e3)} | {_height(dd)} |" if dd else "- | - |"))
        for dd in found:
            if dd.get("true_index") is None:
                lines.append(f"| (found only) | - | - | - | {metrics.fmt(dd['position'], 'mm', 1e3)} | "
                             f"{metrics.fmt(dd['width'], 'mm', 1e3)} | {_height(dd)} |")
        lines.append("")
    return lines


def verdict_report_lines(summary: Mapping, scenario_data: Mapping) -> list:
    """report.md's opening section (results.verdicts): what this run cannot show, first, then each claim it is
    checked on with this run's number and verdict, the paper's claim beside it."""
    from .verdicts import run_verdicts
    v = run_verdicts(summary, scenario_data)
    lines = ["## What this run shows", ""]
    for c in v["conditions"]:
        lines += [("**Degenerate run**: " if c["degenerate"] else "**Note**: ") + c["text"] + ".", ""]
    if v["claims"]:
        lines += ["| claim | this run | verdict | why | paper |", "| --- | --- | --- | --- | --- |"]
        lines += [f"| {c['claim']} | {c['value']} | **{c['verdict']}** | {c['reason']} | {c['paper']} |"
                  for c in v["claims"]]
        lines.append("")
    else:
        lines += ["No claim of the paper is checked on this law.", ""]
    return lines


#: report.md's line where a run folder holds no figures (e.g. a batch case run with --figures none).
NO_FIGURES_NOTE = ("No figures were drawn for this run (e.g. a batch case with `--figures none`); "
                   "`hapamp report {dir}` draws them and rewrites this report from the folder's files.")


def _plugin_lines(scenario_data) -> list:
    """The plug-in files the run used (its law may be one of theirs), as the folder keeps them."""
    items = (scenario_data or {}).get("plugins") or []
    if not items:
        return []
    files = ", ".join(f"`{it.get('file')}` (SHA-256 {str(it.get('sha256'))[:12]}...)" for it in items
                      if isinstance(it, dict))
    return [f"Plug-ins: {files}.", ""]


def replay_lines(scenario_data) -> list:
    """A replay's line (issue 28, docs/replay.md): what it replays, from which file, how it was resampled, and
    what it cannot show; empty for a run whose replica was simulated."""
    r = (scenario_data or {}).get("replica") or {}
    if r.get("source") != "recording":
        return []
    path, sha = r.get("recording"), str(r.get("recording_sha256"))
    what, method = f"`{path}`", "?"
    try:
        from ..blocks import recording_file as recording
        rec = recording.load_cached(path, r.get("recording_sha256"))
        what = f"{rec.describe()} (`{path}`)"
        _, _, method = rec.resampled(float(scenario_data["control_period"]), 2)
    except Exception:  # noqa: BLE001 - the recording moved or changed since the run: say which one it was
        what += " (not readable now)"
    return [f"**Replay**: the replica side is a recording, not simulated: {what}, SHA-256 {sha[:12]}...; "
            f"resampling: {method}. The replica's observers ran on its encoder counts and current references "
            "and its law's payload crossed the channel to the simulated master, hand and law. The loop is open "
            "at the channel: the recorded replica never felt this master (docs/replay.md).", ""]


def write_report_md(out_dir, summary: Mapping, scenario_data: Mapping) -> Path:
    """Write ``out_dir/report.md``: a table of the summary numbers and the figures found in out_dir/figures.

    Figures are linked relative to out_dir (``figures/position.png`` ...), in RUN_FIGURES order, and only
    those whose file exists when this is called (no broken links); with none, a line says how to draw them
    (NO_FIGURES_NOTE). The table's rows are the registered metrics that name a report row
    (:func:`hapamp_sim.results.metrics.report_rows`), each with the paper's
    claim or the target next to the measured value.
    """
    out_dir = Path(out_dir)
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    kind = g("controller")
    rows = metrics.report_rows(summary, scenario_data)
    present = [f for f in RUN_FIGURES if (out_dir / runfolder.FIGURES / f.file).is_file()]
    figure_lines = []
    for f in present:
        figure_lines += [f"## {f.heading}", "", f"![{f.alt}]({runfolder.FIGURES}/{f.file})", ""]
    if not present:
        figure_lines = [NO_FIGURES_NOTE.format(dir="RUN_DIR"), ""]
    lines = [
        f"# Run report: {g('scenario')} ({kind} controller)",
        "",
        f"Surface: {g('surface_kind')}, analysis window {metrics.fmt(g('window_start'), 's')} + "
        f"{metrics.fmt(g('window_duration_s'), 's')} ({g('window_samples')} samples). "
        "Positions are encoder readings, forces RFOB estimates, as in the paper.",
        "",
        *verdict_report_lines(summary, scenario_data),
        f"Paper, Section V (what the paper claims, not what this run shows): "
        f"{_PAPER_CLAIMS.get(kind, 'no claim (not one of the paper laws)')}.",
        "",
        *replay_lines(scenario_data),
        *_plugin_lines(scenario_data),
        *[w + "\n" for w in bandwidth_warnings(summary)],
        *perception_line(summary),
        "| quantity | this run | paper / target |",
        "| --- | --- | --- |",
        *[f"| {a} | {b} | {c} |" for a, b, c in rows],
        "",
        *figure_lines,
        *felt_report_lines(summary),
        "Versions: " + ", ".join(f"{k} {v}" for k, v in (summary.get("versions") or {}).items()),
        "",
    ]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines))
    return path
