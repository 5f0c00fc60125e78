"""What the start of a run needs physically, beyond its size (run_bounds): values that validate but would stop
the run in its first control periods are refused here, before any simulation (issue 31: `validate` is the run's
check). Each is a bound no runnable experiment comes near; each error names the key and the quantities compared.

- the intended scale within the master's travel: where the law couples the positions (POSITION_COUPLED) and
  drives the tip into contact (its steady force > 0), closing the initial gap moves the master
  `controller.position_scale * replica.initial_gap` (x_m = s_x x_r), which must fit in `master.travel_limit`
  (named: `master.travel_limit` when it is shorter than the gap itself, else `controller.position_scale`).
- encoders: one count no coarser than the axis's whole travel (`{side}.encoder_resolution <=
  {side}.travel_limit`); a coarser one reads only 0 or one count (+-resolution: 1e308 m gives infinite
  current references at the first period). Named: the travel limit when only it differs from its default.
- the master holds the hand: in steady contact the master's actuator balances the operator's push (the slow
  mean of the impedance hand relaxes its spring); at most `master.current_limit * master.force_constant` plus
  its Coulomb friction, plus the hand's own spring at the travel limit (`operator.stiffness *
  master.travel_limit`, impedance only). A larger `operator.force` (reached within the run: the ramp) pushes
  the master past its travel.
- the replica holds its law's steady contact force (the law's `steady_force`: F_r^ref, or F_op / beta for the
  SBC) against the arm's weight at the tip (`replica.mass * physics.gravity * replica.com_distance /
  replica.arm_radius`, pressing toward the surface): the weight less the replica's full lift
  (`replica.current_limit * replica.force_constant` plus its Coulomb friction) above that force is an operating
  point no law reaches (a force-reflecting law then pushes the master off its travel).

Light: no numpy.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

from ..errors import ScenarioError
from .schema import KEY_BY_PATH


#: The built-in laws whose master follows the replica's position (x_m = s_x x_r: position (5), the SBC's
#: differential mode); the force law's master follows forces only, and a plug-in law is not judged here.
POSITION_COUPLED = ("position", "sbc")


def reach_checks(f: Mapping[str, Any], err: Callable[[str, str], ScenarioError]) -> None:
    """Raise err(key, message) for the first value (flat resolved values f) that the run's start cannot meet."""
    scale, gap, lim_m = f["controller.position_scale"], f["replica.initial_gap"], f["master.travel_limit"]
    need = scale * gap
    steady = _steady_force(f)
    coupled = f["controller.kind"] in POSITION_COUPLED and steady is not None and steady > 0.0
    if coupled and not need <= lim_m:
        key = "master.travel_limit" if lim_m < gap else "controller.position_scale"
        raise err(key, f"closing the tip's initial gap at the intended scale moves the master "
                       f"controller.position_scale * replica.initial_gap = {scale!r} * {gap!r} = {need:.6g} m, "
                       f"beyond master.travel_limit = {lim_m!r} m")

    for side in ("master", "replica"):
        res, lim = f[f"{side}.encoder_resolution"], f[f"{side}.travel_limit"]
        if not res <= lim:
            unit = "m" if side == "master" else "rad"
            # named: the one of the two that is not its default (the travel limit when only it was changed)
            key = f"{side}.travel_limit" if (res == KEY_BY_PATH[f"{side}.encoder_resolution"].default and
                                              lim != KEY_BY_PATH[f"{side}.travel_limit"].default) \
                else f"{side}.encoder_resolution"
            raise err(key, f"{side}.encoder_resolution = {res!r} {unit}/count is coarser than the axis's whole "
                           f"travel ({side}.travel_limit = {lim!r} {unit}): the encoder would read only 0 or one "
                           f"count (the key is in {unit}/count; the default is "
                           f"{KEY_BY_PATH[f'{side}.encoder_resolution'].default:.4g})")

    hold = f["master.current_limit"] * f["master.force_constant"] + f["master.coulomb_friction"]
    how = (f"master.current_limit * master.force_constant + master.coulomb_friction = {hold:.6g} N")
    if f["operator.model"] == "impedance":
        spring = f["operator.stiffness"] * lim_m
        hold += spring
        how += f", + the hand's spring at the travel limit operator.stiffness * master.travel_limit = {spring:.6g} N"
    ramp, dur = f["operator.ramp_time"], f["duration"]
    push = f["operator.force"] * (min(1.0, dur / ramp) if ramp > 0.0 else 1.0)
    if not push <= hold:
        reached = "" if push == f["operator.force"] else f" ({push:.6g} N reached within the run's ramp)"
        raise err("operator.force", f"{f['operator.force']!r} N{reached} is more than the master can hold against "
                                    f"the hand ({how}): it would be pushed past its travel")

    if steady is None:
        return
    weight = f["replica.mass"] * f["physics.gravity"] * f["replica.com_distance"] / f["replica.arm_radius"]
    lift = f["replica.current_limit"] * f["replica.force_constant"] + f["replica.coulomb_friction"]
    if not weight - lift <= steady:
        raise err("physics.gravity", f"{f['physics.gravity']!r} m/s^2 makes the arm's weight at the tip "
                                     f"(replica.mass * physics.gravity * com_distance / arm_radius = {weight:.6g} N) "
                                     f"press the surface harder than the law's steady contact force "
                                     f"({steady:.6g} N) even with the replica's full lift (replica.current_limit * "
                                     f"replica.force_constant + replica.coulomb_friction = {lift:.6g} N): an "
                                     f"operating point no controller reaches")


def _steady_force(f: Mapping[str, Any]):
    """The chosen law's steady contact force (N), or None where it declares none (or cannot give one here)."""
    from ..blocks.declare import LAWS
    from ..dotted import nest

    law = LAWS.get(f["controller.kind"])
    if law is None or law.steady_force is None:
        return None
    try:
        v = float(law.steady_force(nest(dict(f))))
    except Exception:  # noqa: BLE001 - a plug-in law's own declaration; its checks are its own
        return None
    return v if v == v else None
