"""`hapamp linear`'s outputs: linear.json, linear.npz, the Bode figure, the python-control objects (spec 9).

The loop itself (its matrices and the numbers of linear.json) is hapamp_sim.linear's ``build`` and
``analyse``; this module writes them out and reads them back:

    DIR/
      scenario.yaml        the fully resolved scenario
      versions.json        package and dependency versions
      linear.json          the analysis (spec section 9 keys; NaN and inf written as null) and the model's facts
      linear.npz           A, B, C, D, dt, state_names, input_names, output_names, neutral (JSON text)
      figures/bode.png     |X_m/X_r| and |F_m/F_r| (RFOB estimates) over frequency, with their phases;
                           s_x, beta, the surface frequency and both bandwidths marked
      .hapamp-run          the marker (kind "linear"), written last: only such a folder is ever replaced

The frequency responses here are evaluated with numpy, H(z) = C (z I - A)^-1 B + D at z = exp(j 2 pi f dt)
(f in Hz, dt the control period in s), one linear solve per frequency for the whole stack: the same
transfer python-control's ``StateSpace.__call__`` gives, without its per-call overhead.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple

from ..errors import HapampError, ScenarioError
from ..results.runfolder import FIGURES, MARKER, Layout


class LinearModelError(HapampError):
    """The linear model cannot be built or analysed for this scenario (the CLI: exit 1, one line)."""

#: The linear folder's files (hapamp_sim.results.runfolder's rule: only such a complete folder is replaced).
LINEAR = Layout("linear folder", frozenset({MARKER, "scenario.yaml", "versions.json", "linear.json",
                                            "linear.npz"}),
                frozenset({"bode.png"}), (MARKER, "scenario.yaml", "linear.json", "linear.npz"), kind="linear")

#: Inputs and outputs the tools read (i12.md's interface).
SURFACE, OPERATOR = "surface_height", "operator_force"
X_M, X_R, F_M, F_R = "x_m", "x_r", "f_m_hat", "f_r_hat"


def core():
    """The module providing build / build_batch / analyse (hapamp_sim.linear; tests may stand a toy in)."""
    import hapamp_sim.linear as lin
    return lin


def flat_values(values) -> Dict[str, Any]:
    """The flat {dotted key: value} of a Scenario, a flat dict, or a nested resolved mapping."""
    if hasattr(values, "flat"):
        return dict(values.flat)
    from ..dotted import flatten
    return flatten(values)


# --------------------------------------------------------------------------- frequency responses
def freqresp(loop, freqs_hz, output: str, input: str):
    """H(f) of one output (by name) to one input of a discrete loop, complex array over freqs_hz (Hz)."""
    import numpy as np

    A, B, C, D = (np.asarray(m, float) for m in (loop.A, loop.B, loop.C, loop.D))
    i, o = list(loop.input_names).index(input), list(loop.output_names).index(output)
    z = np.exp(2j * np.pi * np.asarray(freqs_hz, float) * loop.dt)
    n = A.shape[0]
    M = z[:, None, None] * np.eye(n) - A  # (F, n, n)
    x = np.linalg.solve(M, np.broadcast_to(B[:, i], (z.size, n))[..., None])[..., 0]
    return x @ C[o] + D[o, i]


def ratios(loop, freqs_hz) -> Tuple[Any, Any]:
    """(X_m/X_r, F_m/F_r) over freqs_hz, both driven by the surface under the tip (RFOB estimates for the
    forces): the loop's own surface_response where it has one (the height and its rate together)."""
    import numpy as np

    names = list(loop.output_names)
    if hasattr(loop, "surface_response"):
        h = loop.surface_response(freqs_hz, (X_M, X_R, F_M, F_R))
        return h[..., 0] / h[..., 1], h[..., 2] / h[..., 3]
    A, B = np.asarray(loop.A, float), np.asarray(loop.B, float)
    i = list(loop.input_names).index(SURFACE)
    z = np.exp(2j * np.pi * np.asarray(freqs_hz, float) * loop.dt)
    n = A.shape[0]
    x = np.linalg.solve(z[:, None, None] * np.eye(n) - A, np.broadcast_to(B[:, i], (z.size, n))[..., None])[..., 0]
    C, D = np.asarray(loop.C, float), np.asarray(loop.D, float)
    out = {name: x @ C[names.index(name)] + D[names.index(name), i] for name in (X_M, X_R, F_M, F_R)}
    return out[X_M] / out[X_R], out[F_M] / out[F_R]


def state_space(values):
    """The scenario's linear loop as a python-control StateSpace (discrete, dt = control period) with named
    states, inputs and outputs."""
    return core().build(values).to_control()


# --------------------------------------------------------------------------- linear.npz
def save_npz(loop, path) -> None:
    """A, B, C, D, dt, names (unicode arrays) and the neutral states (JSON text) into an .npz (no pickles)."""
    import numpy as np

    np.savez(path, A=np.asarray(loop.A, float), B=np.asarray(loop.B, float), C=np.asarray(loop.C, float),
             D=np.asarray(loop.D, float), dt=np.float64(loop.dt),
             state_names=np.array(list(loop.state_names), dtype=str),
             input_names=np.array(list(loop.input_names), dtype=str),
             output_names=np.array(list(loop.output_names), dtype=str),
             neutral=np.array(json.dumps(_neutral_doc(getattr(loop, "neutral", {})))))


def _neutral_doc(neutral) -> Any:
    try:
        json.dumps(neutral)
        return neutral
    except TypeError:
        return str(neutral)


def load_npz(path):
    """A linear.npz (from `hapamp linear`) back as a python-control StateSpace with its names; ValueError naming
    the file and what is wrong for anything else."""
    import numpy as np
    import control

    try:
        with np.load(path, allow_pickle=False) as z:
            A, B, C, D = (np.asarray(z[k], float) for k in "ABCD")
            dt = float(z["dt"])
            names = {k: [str(s) for s in z[k]] for k in ("state_names", "input_names", "output_names")}
    except (OSError, KeyError, ValueError) as e:
        raise ValueError(f"{path}: not a linear.npz of hapamp linear ({e})") from None
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if A.shape != (n, n) or B.shape != (n, m) or C.shape != (p, n) or D.shape != (p, m) or \
            (len(names["state_names"]), len(names["input_names"]), len(names["output_names"])) != (n, m, p):
        raise ValueError(f"{path}: matrix shapes and names do not agree")
    return control.ss(A, B, C, D, dt, states=names["state_names"], inputs=names["input_names"],
                      outputs=names["output_names"])


# --------------------------------------------------------------------------- linear.json
def versions() -> Dict[str, Optional[str]]:
    """The versions of the run summary's `versions` (and python-control's), read from the installed
    distributions' metadata: importing MuJoCo and SciPy only to ask would be most of `hapamp linear`'s time."""
    import platform
    from importlib import metadata
    from ..version import __version__

    out: Dict[str, Optional[str]] = {"package": __version__}
    for mod in ("mujoco", "numpy", "scipy", "matplotlib", "control"):
        try:
            out[mod] = metadata.version(mod)
        except metadata.PackageNotFoundError:
            out[mod] = None
    out["python"] = platform.python_version()
    return out


def surface_frequency(values: Mapping[str, Any]) -> float:
    """v / the surface's period (Hz), NaN on a flat surface (the summary's surface_frequency_hz)."""
    from ..blocks import surface
    from ..dotted import nest
    return float(surface.temporal_frequency(surface.params(nest(values)), float(values["platform.velocity"])))


def linear_doc(loop, values: Mapping[str, Any], analysis: Mapping[str, Any]) -> Dict[str, Any]:
    """linear.json's content: the scenario's facts, lincore's analysis (spec 9 keys) and the model's names."""
    from ..results.analysis import to_jsonable

    doc: Dict[str, Any] = {
        "scenario": values["name"], "controller": values["controller.kind"],
        "sbc_inverse": values.get("controller.sbc_inverse"),
        "surface_frequency_hz": surface_frequency(values),
        "position_scale_target": float(values["controller.position_scale"]),
        "force_scale_target": float(values["controller.force_scale"]),
    }
    doc.update(analysis)
    at = dict(doc.get("at_surface_frequency") or {})  # a flat surface: no surface frequency, null values
    for k in ("position_scale", "force_scale", "force_phase_deg"):
        at.setdefault(k, None)
    doc["at_surface_frequency"] = at
    doc["model"] = {
        "discrete": True, "dt": float(loop.dt),
        "states": len(loop.state_names), "state_names": list(loop.state_names),
        "input_names": list(loop.input_names), "output_names": list(loop.output_names),
        "neutral": _neutral_doc(getattr(loop, "neutral", {})),
        "friction": "viscous part only (Coulomb friction is not linearised)",
    }
    doc["versions"] = versions()
    return to_jsonable(doc)


# --------------------------------------------------------------------------- the Bode figure
def bode_figure(loop, values: Mapping[str, Any], analysis: Mapping[str, Any], path, changed: str = "") -> None:
    """figures/bode.png: magnitude and phase of X_m/X_r and F_m/F_r, targets and frequencies marked; changed:
    the scenario's changes from its file for the title (results/labels.describe)."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    f_nyq = 0.5 / loop.dt
    f = np.logspace(-2, math.log10(min(f_nyq * 0.99, 5e3)), 300)
    px, pf = ratios(loop, f)
    s_x, beta = float(values["controller.position_scale"]), float(values["controller.force_scale"])
    f_s = surface_frequency(values)
    amp = analysis.get("amplification") or {}
    fig = Figure(figsize=(9, 6.5))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2, sharex=True)
    for col, (h, target, name, bw_key, phase_ref) in enumerate(
            ((px, s_x, "X_m / X_r", "bandwidth_hz", 0.0), (pf, beta, "F_m / F_r (RFOB)", "force_bandwidth_hz",
                                                            180.0))):
        mag, ph = axes[0, col], axes[1, col]
        mag.loglog(f, np.abs(h), color="C0")
        mag.axhline(target, color="k", ls="--", lw=0.8, label=f"{'s_x' if col == 0 else 'beta'} = {target:g}")
        for k in (10 ** (-3 / 20), 10 ** (3 / 20)):
            mag.axhline(target * k, color="0.6", ls=":", lw=0.8, label="+-3 dB" if k > 1 else None)
        deg = np.mod(np.degrees(np.angle(h)), 360.0)
        if col == 0:
            deg = np.where(deg > 180.0, deg - 360.0, deg)
        ph.semilogx(f, deg, color="C0")
        ph.axhline(phase_ref, color="k", ls="--", lw=0.8)
        if col == 1:
            for d in (160.0, 200.0):
                ph.axhline(d, color="0.6", ls=":", lw=0.8, label="180 +- 20 deg" if d > 180 else None)
            ph.legend(fontsize=7, loc="best")
        for ax in (mag, ph):
            if math.isfinite(f_s):
                ax.axvline(f_s, color="C3", lw=1.0, label=f"surface {f_s:.3g} Hz" if ax is mag else None)
            bw = amp.get(bw_key)
            if isinstance(bw, (int, float)) and bw > 0 and math.isfinite(bw):
                ax.axvline(bw, color="C2", ls="-.", lw=1.0, label=f"bandwidth {bw:.3g} Hz" if ax is mag else None)
            ax.grid(True, which="major", alpha=0.3)
            ax.minorticks_off()  # log axes' minor ticks: most of the drawing time, little information
        bw = amp.get(bw_key)
        mag.set_title(f"{name}: bandwidth {bw:.3g} Hz" if isinstance(bw, (int, float)) else name, fontsize=10)
        mag.set_ylabel("magnitude (-)")
        ph.set_ylabel("phase (deg)")
        ph.set_xlabel("frequency (Hz)")
        mag.legend(fontsize=7, loc="best")
    from ..results.labels import title
    head = title("linear loop", values["name"], values.get("controller.kind"), changed)
    head = head.replace("\n", f" ({'stable' if analysis.get('stable') else 'UNSTABLE'})\n", 1) if "\n" in head \
        else head + f" ({'stable' if analysis.get('stable') else 'UNSTABLE'})"
    fig.suptitle(head, fontsize=11)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.09, top=1 - (0.6 + 0.2 * head.count("\n")) / 6.5,
                        wspace=0.28, hspace=0.12)
    fig.savefig(path, dpi=100, format="png")


# --------------------------------------------------------------------------- hapamp linear
def linearise(scenario) -> Tuple[Any, Dict[str, Any], Dict[str, Any]]:
    """(loop, flat values, analysis dict) of a Scenario."""
    values = flat_values(scenario)
    c = core()
    try:
        loop = c.build(scenario)
        return loop, values, c.analyse(loop, scenario)
    except ScenarioError:  # the scenario's own law or channel has no linear form (NoLinearModel): exit 2
        raise
    except Exception as e:  # noqa: BLE001 - the model's refusal of a scenario it does not cover: one line
        raise LinearModelError(f"{getattr(scenario, 'source', None) or values.get('name')}: the linear model cannot "
                               f"be built for this scenario: {type(e).__name__}: {e}") from None


def write_linear(out, scenario, overwrite: bool = False) -> Tuple[Path, Dict[str, Any]]:
    """Write `hapamp linear`'s folder at `out` atomically (runfolder.publish with the LINEAR layout); return
    (its path, linear.json's content)."""
    from ..results import runfolder

    out = Path(out).absolute()
    runfolder.check_target(out, overwrite, LINEAR)
    loop, values, analysis = linearise(scenario)
    doc = linear_doc(loop, values, analysis)

    def fill(tmp: Path) -> None:
        (tmp / "scenario.yaml").write_text(scenario.to_yaml())
        (tmp / "versions.json").write_text(json.dumps(versions(), indent=2) + "\n")
        (tmp / "linear.json").write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
        save_npz(loop, tmp / "linear.npz")
        (tmp / FIGURES).mkdir()
        from ..results.labels import changes, describe
        bode_figure(loop, values, analysis, tmp / FIGURES / "bode.png", describe(changes(scenario)))

    return runfolder.publish(out, fill, overwrite, LINEAR), doc


def summary_lines(doc: Mapping[str, Any]) -> Sequence[str]:
    """The short summary `hapamp linear` prints."""
    from ..results.metrics import fmt, get

    keys = (("stable", ""), ("stable_in_contact", ""), ("approach.stable", ""), ("spectral_radius", ""),
            ("largest_other_modulus", ""), ("min_damping_ratio", ""), ("slowest_decay_rate_per_s", "1/s"),
            ("at_surface_frequency.position_scale", ""), ("at_surface_frequency.force_scale", ""),
            ("at_surface_frequency.force_phase_deg", "deg"), ("amplification.bandwidth_hz", "Hz"),
            ("amplification.force_bandwidth_hz", "Hz"))
    lines = [f"  {k:<40s} {fmt(get(doc, k), u)}" for k, u in keys if get(doc, k, "absent") != "absent"]
    n = len(doc.get("neutral_modes") or [])
    lines.append(f"  {'neutral_modes':<40s} {n}")
    return lines
