"""Analytic contact: the exact read-head sphere on the exact surface profile.

The profile is extruded across the travel direction, so the problem lives in
the x-z plane. The closest point of the curve z = z_s + h(u) to the sphere
centre c is found by Newton iteration on
    g(u) = (u - c_u) + (h(u) - c_z') h'(u) = 0,   c_z' = c_z - z_s,
started at u = c_u (or the previous step's solution). Near a touching sphere it is well
posed while R / rho_min < 1 (rho_min: the profile's smallest radius of curvature, 1 / (A k^2) for a
sinusoid; the tip follows the troughs, checked at validation by surface.py): there
g'(u) = 1 + h'^2 + (h - c_z') h'' > 0. Far above a trough (centre more than R above it)
the squared distance need not be convex; a scan of the +-R neighbourhood then restarts
the iteration (see closest_point).

The profile is whatever surface.py's tuple `sp` describes: heights and derivatives come from
it, and its crest (>= max h) bounds the clearance test.

A TABULATED profile (surface.py) is not searched: its table holds the tip-centre locus L (the
profile dilated by the tip disc: every centre on it touches the profile), and the contact reads it in
O(1) (`_tabulated_contact`): the centre (c_u, c_z') penetrates when c_z' < L(c_u), along the locus
normal n = (-L', 1) / sqrt(1 + L'^2), by delta = (L(c_u) - c_z') / sqrt(1 + L'^2): the distance to the
locus's tangent line, which is R - d; the locus's curvature kappa_L makes the exact distance differ
by kappa_L (delta tan(alpha))^2 / 2 at most to second order (alpha: the slope angle; docs/envelope.md).

Penetration is delta = R - d (d: distance from the centre to the curve). The
compliant law F = k delta + c d(delta)/dt acts along the outward normal and is
never adhesive (F >= 0). Both bodies get it as generalised forces: the hinge
(through the tip Jacobian) and, as reaction, the platform slide.

Tip friction (`tip_friction`, off when contact.friction = 0): a regularised Coulomb law with a viscous part
and an optional Stribeck curve, along the sliding velocity v_t of the contact point in the tangent plane
(t1 = (n_z, 0, -n_u) along the profile, t2 = y across it), s = |v_t|:
    F_t = -(mu(s) N / sqrt(s^2 + v_eps^2) + c_v) v_t,
    mu(s) = mu_k + (mu_s - mu_k) exp(-(s / v_S)^2)                       (Stribeck, Armstrong-Helouvry 1994)
For s >> v_eps it is Coulomb's mu(s) N opposing the sliding (relative error (v_eps / s)^2 / 2); below v_eps
it is a stiff viscous law of slope mu_s N / v_eps (stiction as "creep" at |v| ~ v_eps F / (mu_s N)).
Regularised, not a constraint, because the analytic contact is an explicit force per physics step on a
servoed platform: a stick constraint would need an implicit solve coupling hinge and platform, which the
explicit loop does not have; the regularised law's slope is checked against the timestep (`check`).
"""
from __future__ import annotations

import math

from .surface_kernel import TABULATED, height, height_derivatives, tip_locus
from ..jit import jitable

#: The contact routes (scenario `contact.model`): analytic, this module's sphere on the exact profile applied
#: as generalised forces (plant.py); mujoco, MuJoCo's own collision with the surface's hfield (model.py).
ROUTES = ("analytic", "mujoco")

NEWTON_MAX_ITER = 8
NEWTON_TOL = 1e-13  # m; six orders below the 1e-7 m encoder resolution
SCAN_POINTS = 65  # fallback scan of the +-R neighbourhood (R / 32 spacing), rarely needed


@jitable
def _newton(cu, cz, sp, u):
    """Newton iteration on g(u) = 0 from u. Returns (u, h, h', ok): ok when it converged to a
    minimum of the distance (g' > 0), not a maximum."""
    h = hp = 0.0
    for _ in range(NEWTON_MAX_ITER):
        h, hp, hpp = height_derivatives(sp, u)
        g = (u - cu) + (h - cz) * hp
        gp = 1.0 + hp * hp + (h - cz) * hpp
        if gp <= 0.0:
            return u, h, hp, False
        du = g / gp
        u -= du
        if abs(du) < NEWTON_TOL:
            return u, h, hp, True
    return u, h, hp, False


@jitable
def closest_point(cu, cz, sp, u_start, radius):
    """Closest point of the profile curve (surface tuple sp) to the point (cu, cz), cz relative to the mean level.

    Newton iteration from u_start (cu, or the previous step's solution: the plant warm-starts
    it, which saves two iterations a step). The squared distance is convex near a touching
    sphere (R A k^2 < 1) but need not be for a centre high above a trough, where Newton can
    wander or stop on a maximum: then the profile within `radius` of cu, where a touching
    sphere's contact point must lie, is scanned and Newton restarted from the nearest sample.
    Returns (u*, h, h'): the point (m) and the profile height (m) and slope there, those of
    the last iterate (within NEWTON_TOL of u*).
    """
    u, h, hp, ok = _newton(cu, cz, sp, u_start)
    if ok:
        return u, h, hp
    best = cu
    d2_best = math.inf
    for i in range(SCAN_POINTS):
        us = cu - radius + 2.0 * radius * i / (SCAN_POINTS - 1)
        dz = height(sp, us) - cz
        d2 = (us - cu) * (us - cu) + dz * dz
        if d2 < d2_best:
            best = us
            d2_best = d2
    u, h, hp, ok = _newton(cu, cz, sp, best)
    if not ok:  # keep the sample: its distance is within the scan's resolution of the minimum
        u = best
        h, hp, _ = height_derivatives(sp, u)
    return u, h, hp


@jitable
def _normal_force(nu, nz, pen, u, vu, vz, stiffness, damping):
    """The compliant law both contact branches share: (fn, nu, nz, pen, u) with fn = k pen + c d(pen)/dt,
    never adhesive (N), and 0 when apart (pen <= 0)."""
    if pen <= 0.0:
        return 0.0, nu, nz, pen, u
    pen_rate = -(vu * nu + vz * nz)
    fn = stiffness * pen + damping * pen_rate
    if fn < 0.0:
        fn = 0.0
    return fn, nu, nz, pen, u


@jitable
def _tabulated_contact(cu, cz, vu, vz, radius, sp, stiffness, damping):
    """sphere_contact on a TABULATED profile: the locus lookup (module docstring); same returns.
    The closest point is the centre less the distance R - pen along the normal."""
    lo, lp = tip_locus(sp, cu)
    inv = 1.0 / math.sqrt(1.0 + lp * lp)
    nu = -lp * inv
    nz = inv
    pen = (lo - cz) * inv
    u = cu + (radius - pen) * lp * inv
    return _normal_force(nu, nz, pen, u, vu, vz, stiffness, damping)


@jitable(inline=True)
def sphere_contact(cu, cz, vu, vz, radius, sp, stiffness, damping, u_start):
    """Contact of a sphere (centre cu, cz; velocity vu, vz relative to the surface) with the profile.

    Inputs in m, m/s; sp: the surface (surface.SurfaceParams); cz relative to the surface mean level;
    stiffness N/m, damping N s/m;
    u_start: where the closest-point search starts (m; cu when nothing better is known).
    Returns (fn, nu, nz, pen, u*): normal force magnitude (N, >= 0), outward unit normal
    components (nu along travel, nz up), penetration (m; <= 0 when apart, and then only a
    lower bound of minus the gap) and the closest point (m; cu when above every crest).
    """
    if sp.kind == TABULATED:  # O(1) on the locus table; the harmonics' path below is untouched
        return _tabulated_contact(cu, cz, vu, vz, radius, sp, stiffness, damping)
    clearance = cz - radius - sp.crest
    if clearance > 0.0:  # above the highest crest: no contact, no Newton iteration needed
        return 0.0, 0.0, 1.0, -clearance, cu
    u, h, hp = closest_point(cu, cz, sp, u_start, radius)
    du = cu - u
    dz = cz - h
    d = math.sqrt(du * du + dz * dz)
    if d > 0.0:
        nu = du / d
        nz = dz / d
    else:  # centre exactly on the curve: use the curve normal
        inv = 1.0 / math.sqrt(1.0 + hp * hp)
        nu = -hp * inv
        nz = inv
    # A centre below the curve means the sphere has sunk more than its radius in;
    # the normal then points from the centre to the curve and must be flipped.
    # (Only possible when the closest point lies above the centre.)
    if dz < 0.0 and cz < height(sp, cu):
        pen = radius + d
        nu = -nu
        nz = -nz
    else:
        pen = radius - d
    return _normal_force(nu, nz, pen, u, vu, vz, stiffness, damping)


@jitable
def tip_friction(fn, v1, v2, mu_k, mu_s, v_s, c_v, v_eps):
    """Friction on the tip (N) along the tangents t1, t2, for normal force fn (N) and the contact point's
    sliding velocity (v1, v2) (m/s, tip relative to surface); mu_k, mu_s (kinetic, static coefficients),
    v_s (Stribeck velocity, m/s), c_v (viscous, N s/m), v_eps (regularisation velocity, m/s).
    Returns (f1, f2): F_t = -(mu(s) fn / sqrt(s^2 + v_eps^2) + c_v) v_t (module docstring)."""
    s2 = v1 * v1 + v2 * v2
    mu = mu_k
    if mu_s != mu_k:
        mu = mu_k + (mu_s - mu_k) * math.exp(-s2 / (v_s * v_s))
    g = mu * fn / math.sqrt(s2 + v_eps * v_eps) + c_v
    return -g * v1, -g * v2


@jitable
def tip_friction_slope(fn, v1, v2, mu_k, mu_s, v_s, c_v, v_eps):
    """d f1 / d v1 (N s/m) of tip_friction (same arguments): for F_t = -G(s) v_t, -G - G'(s) v1^2 / s, with
    G(s) = mu(s) fn / sqrt(s^2 + v_eps^2) + c_v and G'(s) = fn (mu'(s) / sqrt(s^2 + v_eps^2) - mu(s) s /
    (s^2 + v_eps^2)^(3/2)), mu'(s) = -2 (mu_s - mu_k) s / v_S^2 exp(-(s / v_S)^2). Positive where the friction
    falls with speed faster than the regularisation's rise (the Stribeck curve's stick-slip range)."""
    s2 = v1 * v1 + v2 * v2
    q = s2 + v_eps * v_eps
    sq = math.sqrt(q)
    mu = mu_k
    dmu = 0.0  # d mu / d s, divided by s
    if mu_s != mu_k:
        e = math.exp(-s2 / (v_s * v_s))
        mu = mu_k + (mu_s - mu_k) * e
        dmu = -2.0 * (mu_s - mu_k) / (v_s * v_s) * e
    g = mu * fn / sq + c_v
    dg_over_s = fn * (dmu / sq - mu / (q * sq))  # G'(s) / s
    return -g - dg_over_s * v1 * v1


def friction_slope(mu_s, fn, v_eps, c_v):
    """The regularised friction law's largest slope dF/dv (N s/m) at normal force fn (N): at s = 0, mu_s fn /
    v_eps + c_v (the Stribeck term only lowers it: its slope is negative)."""
    return mu_s * fn / v_eps + c_v


def friction_linear_form(slope, radius, cos0, lever):
    """Linear form of the tip friction's hinge torque (plant_forces) about steady sliding at the drag speed V on a
    locally level surface, with normal force f0: slope = g0 = mu(V) f0 / sqrt(V^2 + v_eps^2) + c_v (N s/m, the
    law's F / s there), lever = r sin(theta0) + R (m).

    With u = -V t the surface under the tip rises at ds/dt = -V h', so the profile's slope, the friction's path
    to the hinge, is h' = -s_dot / V: tau_f = -g0 V r cos0 h' = g0 r cos0 s_dot (first order in h'), and the
    cross-travel sliding v2 = -lever theta_dot adds the damping -g0 lever^2 theta_dot. Inputs theta_dot (rad/s),
    surface_rate (m/s); output tau (N m on the hinge). Left out: the normal force's change times h' (second
    order), the Stribeck slope d mu / d s (the platform's speed is held: no first-order change of s along t1).
    """
    from .linear_form import static
    return static(("theta_dot", "surface_rate"), ("tau",),
                  {("tau", "surface_rate"): slope * radius * cos0, ("tau", "theta_dot"): -slope * lever * lever})


def linear_form(stiffness, damping, radius, cos0, sin0, f0):
    """Linear form of the analytic contact (sphere_contact as plant_forces applies it to the hinge) about a
    steady contact at angle theta0 (cos0, sin0) with normal force f0 (N), surface locally level.

    Inputs theta (rad), theta_dot (rad/s), surface_height s (m, up), surface_rate (m/s, ds/dt); outputs
    fn (N), tau (N m, on the hinge), f_r_true (N, tip-equivalent):
      pen = s + r cos0 theta (+ const),  pen_rate = s_dot + r cos0 theta_dot   (tip height r sin theta down),
      fn = k pen + c pen_rate,  tau = -r cos(theta) fn ~ -r cos0 fn + r sin0 f0 theta,
      f_r_true = cos(theta) fn ~ cos0 fn - sin0 f0 theta.
    Left out: the slope's tilt of the normal (nz^2 = 1 / (1 + h'^2): up to (A k)^2 of k at the steepest point,
    (A k)^2 / 2 on average, varying at twice the surface frequency; the paper's surface 1 (A = 0.3 mm,
    lambda = 10 mm): 3.5 % and 1.8 %, surface 2 (lambda = 5 mm): 14 % and 7.1 %) and the loss of contact
    (fn >= 0).
    """
    from .linear_form import static
    k, c, r = stiffness, damping, radius
    fn = {"theta": k * r * cos0, "theta_dot": c * r * cos0, "surface_height": k, "surface_rate": c}
    D = {("fn", n): v for n, v in fn.items()}
    D.update({("tau", n): -r * cos0 * v for n, v in fn.items()})
    D.update({("f_r_true", n): cos0 * v for n, v in fn.items()})
    D[("tau", "theta")] = D[("tau", "theta")] + r * sin0 * f0
    D[("f_r_true", "theta")] = D[("f_r_true", "theta")] - sin0 * f0
    return static(("theta", "theta_dot", "surface_height", "surface_rate"), ("fn", "tau", "f_r_true"), D)


#: Tip-friction parts the mujoco route does not model (MuJoCo's frictional contact is Coulomb only): refused there.
MUJOCO_REFUSED = ("contact.friction_static", "contact.friction_viscous")


def check_friction(f, err, steady_force) -> None:
    """Raise err(key, message) for tip friction the route cannot run or the explicit step does not resolve.

    steady_force: the law's steady contact force (N, or None: the resolution check is skipped). The regularised
    law's slope g = mu_s N / v_eps + c_v (friction_slope) is applied explicitly per physics step h, like the
    contact's damping, so g h / m < 1 for each body it loads: the platform (m_p; the whole friction along t1)
    and the hinge through the levers r |n_u| <= r (along t1) and r sin(theta_max) + R (along t2), effective
    mass J / lever^2 with J = M_r r^2."""
    mu, mu_s = f["contact.friction"], f["contact.friction_static"]
    if mu_s < mu:
        raise err("contact.friction_static", f"{mu_s!r} is below contact.friction = {mu!r}: the static "
                  f"coefficient must be at least the kinetic one")
    if f["contact.model"] == "mujoco":
        if mu_s != mu:
            raise err("contact.friction_static", f"{mu_s!r} differs from contact.friction = {mu!r}: the mujoco "
                      f"route's frictional contact is Coulomb only (no Stribeck curve or stiction); use "
                      f"contact.model analytic")
        if f["contact.friction_viscous"] > 0.0:
            raise err("contact.friction_viscous", f"{f['contact.friction_viscous']!r} N s/m: the mujoco route's "
                      f"frictional contact is Coulomb only (no viscous part); use contact.model analytic")
        return
    if steady_force is None or not (mu_s > 0.0 or f["contact.friction_viscous"] > 0.0):
        return
    h, v_eps = f["timestep"], f["contact.friction_regularisation"]
    g = friction_slope(mu_s, steady_force, v_eps, f["contact.friction_viscous"])
    r, big_r = f["replica.arm_radius"], f["replica.tip_radius"]
    lever2 = r * r + (r * math.sin(min(f["replica.travel_limit"], 0.5 * math.pi)) + big_r) ** 2
    m_hinge = f["replica.mass"] * r * r / lever2
    m = min(f["platform.mass"], m_hinge)
    if not g * h / m < 1.0:
        need = mu_s * steady_force / max(m / h - f["contact.friction_viscous"], 1e-300)
        raise err("contact.friction_regularisation",
                  f"the explicit tip friction is not resolved by the timestep: its slope (contact.friction_static * "
                  f"steady force / contact.friction_regularisation + contact.friction_viscous) * timestep / mass = "
                  f"{g * h / m:.4g} >= 1 (steady force {steady_force:.4g} N, mass {m:.4g} kg); raise "
                  f"contact.friction_regularisation above {need:.4g} m/s")


def check_lateral(f, err) -> None:
    """Raise err(key, message) for a lateral tip compliance (replica.lateral_stiffness > 0) the route cannot run
    or the step does not resolve. plant.lateral_step is implicit in its damper and the friction's slope, explicit
    in its spring and in the contact's own force along x (stiffness k n_u^2 <= k, damping c n_u^2 <= c): on the
    modal mass m_x, sqrt((k_x + k) / m_x) h < 1 and c h / m_x < 1 (|n_u| <= 1), as the hinge's check has them."""
    if not f["replica.lateral_stiffness"] > 0.0:
        return
    if f["contact.model"] == "mujoco":
        raise err("replica.lateral_stiffness", f"{f['replica.lateral_stiffness']!r} N/m: the tip's lateral "
                  f"compliance is a degree of freedom of the analytic route only (the mujoco route's tip is fixed "
                  f"to the arm); use contact.model analytic or 0")
    h, m = f["timestep"], f["replica.lateral_mass"]
    k = f["contact.stiffness"] + f["replica.lateral_stiffness"]
    wh = math.sqrt(k / m) * h
    if not wh < 1.0:
        raise err("replica.lateral_mass", f"the tip's lateral mode is not resolved by the timestep: "
                  f"sqrt((contact.stiffness + replica.lateral_stiffness) / replica.lateral_mass) * timestep = "
                  f"{wh:.4g} >= 1; raise replica.lateral_mass above {k * h * h:.4g} kg")
    ch = f["contact.damping"] * h / m
    if not ch < 1.0:
        raise err("replica.lateral_mass", f"the explicit contact damping is not resolved on the tip's lateral "
                  f"mode: contact.damping * timestep / replica.lateral_mass = {ch:.4g} >= 1; raise "
                  f"replica.lateral_mass above {f['contact.damping'] * h:.4g} kg")


def check(f, err) -> None:
    """Raise err(key, message) for an analytic contact (contact.model analytic) that the physics step does not
    resolve (the scenario's flat values f)."""
    if f["contact.model"] != "analytic":
        return
    h = f["timestep"]
    # The analytic contact force is applied explicitly once per physics step, so the
    # contact oscillator sqrt(k/m) must be resolved by it (conservatively w*h < 1).
    m = f["replica.mass"]
    kc = f["contact.stiffness"]
    wh = math.sqrt(kc / m) * h
    if wh >= 1.0:
        raise err("contact.stiffness",
                  f"the explicit analytic contact is not resolved by the timestep: "
                  f"sqrt(contact.stiffness / replica.mass) * timestep = {wh:.4g} >= 1; lower "
                  f"contact.stiffness below {m / (h * h):.4g} N/m or timestep below "
                  f"{math.sqrt(m / kc):.4g} s")
    # Same for the explicit damping term: c h / m < 1 keeps it from overshooting in one step.
    ch = f["contact.damping"] * h / m
    if ch >= 1.0:
        raise err("contact.damping",
                  f"the explicit analytic contact damping is not resolved by the timestep: "
                  f"contact.damping * timestep / replica.mass = {ch:.4g} >= 1; lower contact.damping "
                  f"below {m / h:.4g} N s/m")
