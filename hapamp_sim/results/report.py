"""The files of a run folder: write_run and redraw (docs/contract.md, "What a run folder holds"; the folder itself: runfolder).

A run folder, its files written here by :func:`write_run` and published by runfolder.publish::

    DIR/
      scenario.yaml        the fully resolved scenario (text as given)
      summary.json         analysis.summarize() output, indent 2, NaN -> null
      versions.json        package and dependency versions
      signals.npz          Signals.to_npz (format: hapamp_sim.results.signals docstring)
      signals.mat          optional, Signals.to_mat
      surface.npz          the realised profile over the travel: x, height, envelope (the tip's closing),
                           locus_minus_radius (blocks/envelope.py run_profile)
      figures/position.png (a) x_m and s_x x_r vs time, mm        (paper Figs. 9-11 a)
      figures/force.png    (b) f_m and -beta f_r vs time, N       (paper Figs. 9-11 b)
      figures/fft.png      (c) master-side amplitude spectra of position (mm) and force (N)
      figures/profile.png  true surface, tip envelope and felt profile over platform position, defect zooms
      figures/psd.png      their PSDs over cycles/m (and Hz at v), reproduction gain and coherence
      report.md            the figures and a table of the summary numbers
      .hapamp-run          the marker (package, version), written last: only such a folder is ever replaced

The figures are figures' (RUN_FIGURES, draw_figures, compare_figure: paper Fig. 12), report.md's text is
report_md's; this module writes the folder (write_run) and redraws one (redraw, `hapamp report`). The names
in __all__ are the public API (notebooks/, docs/contract.md, docs/workflows.md).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Optional

from . import analysis, labels, runfolder
from ..blocks import envelope
from ..errors import ScenarioError
from ..exits import why
from .figures import (RUN_FIGURES, RunFigure, compare_figure, draw_figures, figure_fft, figure_force, figure_position,
                      figure_profile, figure_psd)
from .report_md import write_report_md
from .signals import Signals
from ..version import versions

__all__ = [
    "figure_position", "figure_force", "figure_fft", "figure_profile", "figure_psd", "compare_figure",
    "write_report_md", "write_run", "RUN_FIGURES", "RunFigure", "draw_figures", "redraw",
]


def _dump_json(obj, path: Path) -> None:
    path.write_text(json.dumps(analysis.to_jsonable(obj), indent=2, allow_nan=False) + "\n")


def write_run(out_dir, scenario_yaml_text: str, signals: Signals, summary: Mapping,
              write_mat: bool = False, overwrite: bool = False, figures: bool = True,
              profile: Optional[Mapping] = None, spatial_result: Optional[Mapping] = None,
              figure_processes: int = 1, plugins: Optional[Mapping[str, str]] = None,
              write_recording: bool = False) -> Path:
    """Write a complete run folder at ``out_dir``, atomically; return its path.

    The files are drawn and formatted here and written into the staging folder that
    hapamp_sim.results.runfolder.publish then completes (marker last) and renames into
    place: ``out_dir`` either does not exist or is complete; on any exception
    (KeyboardInterrupt included) nothing is left behind and the exception re-raised.

    If ``out_dir`` exists: with ``overwrite`` and a complete run folder there
    (its marker, nothing but what a run writes: runfolder.not_a_run) it is replaced;
    otherwise FileExistsError, and nothing is touched (checked before drawing and again
    just before the rename).

    figures: draw RUN_FIGURES into figures/ (False: no figures/ folder, and matplotlib is not imported;
    report.md then says how to draw them later: `hapamp report`, :func:`redraw`). profile: the run's
    realised profile (blocks.envelope.run_profile of this scenario) when the caller has it already (the
    analysis' Run.profile), so surface.npz does not compute it a second time; spatial_result: the
    analysis' results/spatial.analyse of this run, so the felt-profile figures reuse it. figure_processes: as
    draw_figures' processes (2: the figures shared with a forked child, `hapamp run`'s choice). plugins: {file
    name: text} of the plug-ins the run used, written into plugins/ (the scenario YAML names them there).
    write_recording: also recording.npz, the replica recording of the run (`log.recording`; blocks/recording_file.py).

    Figures are drawn from ``runfolder.load_yaml_text(scenario_yaml_text)``, i.e. from
    the same resolved scenario that is stored; their titles add the changes its comment line records
    (results/labels.py, written by api.run).
    """
    out = Path(out_dir).absolute()
    runfolder.check_target(out, overwrite)
    scenario_data = runfolder.load_yaml_text(scenario_yaml_text)
    changed = labels.read_comment(scenario_yaml_text) or None

    def fill(tmp: Path) -> None:
        (tmp / "scenario.yaml").write_text(scenario_yaml_text)
        if plugins:
            (tmp / runfolder.PLUGINS).mkdir()
            for name, text in plugins.items():
                (tmp / runfolder.PLUGINS / name).write_text(text, encoding="utf-8")
        _dump_json(summary, tmp / runfolder.SUMMARY)
        _dump_json(summary.get("versions") or versions(), tmp / "versions.json")
        signals.to_npz(tmp / "signals.npz")
        # x, true height, tip envelope
        envelope.write_run_profile(tmp / "surface.npz", scenario_data, profile=profile)
        if write_mat:
            signals.to_mat(tmp / "signals.mat")
        if write_recording:
            from ..blocks.recording_file import from_signals
            (tmp / "recording.npz").write_bytes(  # the staging folder: published whole with the run
                from_signals(signals, scenario_data, str(out), {"run_dir": str(out), "engine": summary.get("engine")}
                             ).to_bytes())
        if figures:
            draw_figures(tmp, signals, scenario_data, summary, processes=figure_processes, profile=profile,
                         spatial_result=spatial_result, changed=changed)
        write_report_md(tmp, summary, scenario_data)

    return runfolder.publish(out, fill, overwrite)


def redraw(run_dir, processes: int = 1) -> list:
    """`hapamp report RUN_DIR`: draw a complete run folder's figures and rewrite its report.md from its
    signals.npz, scenario.yaml and summary.json; returns the files written.

    Nothing else in the folder is touched: they are drawn into a temporary folder inside RUN_DIR that
    runfolder.replace_figures swaps into place, so on any failure or interrupt the folder keeps its old
    figures and report. ScenarioError (exit 2) for a folder that is not a complete run folder
    (runfolder.not_a_run) or whose files cannot be read. processes: as draw_figures'.
    """
    run_dir = Path(run_dir).absolute()
    problem = runfolder.not_a_run(run_dir, runfolder.RUN._replace(files=runfolder.RUN.files | {runfolder.CASE_META}))
    if problem is not None:
        raise ScenarioError(run_dir, None, f"not a complete hapamp run folder: {problem}")
    signals, scenario_data, summary = runfolder.read_run(run_dir)
    try:
        changed = labels.read_comment((run_dir / "scenario.yaml").read_text(encoding="utf-8")) or None
    except (OSError, UnicodeDecodeError):  # read_run has read it: a file gone meanwhile draws plain titles
        changed = None
    paths = []

    def fill(tmp: Path) -> None:
        try:
            paths.extend(draw_figures(tmp, signals, scenario_data, summary, processes=processes, changed=changed))
            write_report_md(tmp, summary, scenario_data)  # links what tmp/figures holds: the same files
        except (KeyError, TypeError, ValueError, AttributeError, IndexError, ArithmeticError) as exc:
            # the folder's files passed read_run's checks by type but not what the drawing needs of them
            # (a value a run never writes): the folder is the input, so exit 2 naming it
            raise ScenarioError(run_dir, None, f"cannot be drawn from its files: {why(exc)}") from None

    runfolder.replace_figures(run_dir, fill)
    final = run_dir / runfolder.FIGURES
    return [final / p.name for p in paths] + [run_dir / "report.md"]
