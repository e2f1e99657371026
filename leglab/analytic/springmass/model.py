"""Thesis ch. II: spring-mass models of the long-jump take-off (scipy integration).

* ``"simple"``: point mass on a linear leg spring (Eq. 5).
* ``"lengthening"``: the rest length grows with the leg angle, l(alpha) = r0 + eps (alpha - alpha0) (Eq. 2;
  eps in m/deg as in Tab. 1).
* ``"twomass"``: body mass m1 gliding on a massless rod pinned at the contact point, with the leg spring;
  a distal mass m2 fixed to the rod at r2 = lambda r0 through the visco-elastic coupling of Eqs. 6, 7, 9
  in radial (dq) and tangential (ds) direction (Eqs. 8a-d, integrated exactly; see docs/provenance.md D3).

The parameter studies (Fig. 5 sweep, the GRF fit) are :mod:`leglab.analytic.springmass.studies`.

Leg angle alpha: angle of the leg (contact point -> body) to the ground behind it, the angle of attack at
touch-down; it grows during contact.  Jump distance: ch. IV Eq. A10 from the contact point.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.integrate import solve_ivp

from leglab.physics import contact, params
from leglab.physics.ballistics import forward_distance
from leglab.physics.grf import grf_peaks
from leglab.physics.params import GRAVITY
from leglab.results import SimulationResult, SpringMassResult
from leglab.util.validate import ArgumentError, choice, number

MODELS = ("simple", "lengthening", "twomass")


@dataclass(frozen=True)
class TwoMass:
    """Two-mass parameters, defaults: ch. II Tab. 1 model means (c = d x 1 m/s and nu = 3: choices)."""

    mu: float = params.CH2_TAB1_TWOMASS["mu"]            # m2 / m1
    lam: float = params.CH2_TAB1_TWOMASS["lam"]          # r2 / r1 at touch-down
    log10_d: float = params.CH2_TAB1_TWOMASS["log10_d"]  # coupling damping constant
    c_over_d: float = 1.0          # m/s
    nu: float = 3.0                # coupling exponent (ch. II: 2.5-4.5)
    v2: float = params.CH2_TAB1_TWOMASS["v2"]            # m/s, initial speed of the swing mass
    alpha_v2_deg: float = params.CH2_TAB1_TWOMASS["alpha_v2_deg"]  # its direction below horizontal

    @property
    def d(self):
        return 10.0 ** self.log10_d

    @property
    def c(self):
        return self.d * self.c_over_d


#: the reference jump's values (:data:`leglab.physics.params.CH2_REFERENCE`: ch. II Fig. 5 caption and Tab. 1)
REF = params.CH2_REFERENCE


def _check(name, value, low, high=None, low_open=True):
    number(name, value, low, high, lo_open=low_open, hi_open=True)


def validate_inputs(model, k, alpha0_deg, v0, v0y, mass, leg_length, eps, tm, max_lengthening=None) -> None:
    """Check the inputs of a spring-mass ``model`` (ch. II Tab. 1 quantities, SI; ``tm`` the two-mass coupling);
    raises ArgumentError naming the parameter, its value and the valid range."""
    choice("model", model, MODELS)
    _check("k", k, 0.0, 1e7)  # N/m; the thesis's sweeps reach 40 kN/m, a leg is never as stiff as 10 MN/m
    _check("alpha0_deg", alpha0_deg, 0.0, 90.0)
    _check("v0", v0, 0.0, 50.0)  # forward run-up: v0 <= 0 has no jump (Eq. A10 would give a negative distance)
    _check("v0y", v0y, -20.0, 20.0)
    _check("mass", mass, 1.0, 1000.0, low_open=False)  # kg; below 1 kg the stiff ODE crawls (fuzz suite)
    _check("leg_length", leg_length, 0.1, 10.0, low_open=False)
    _check("eps", eps, -0.05, 0.05)  # m/deg; Tab. 1: 3.36e-3 +- 1.44e-3 (1 m/deg gave a -1361 m "jump")
    if max_lengthening is not None:
        _check("max_lengthening", max_lengthening, 0.0, leg_length, low_open=False)  # m, at most doubling the leg
    if model == "twomass":
        _check("mu", tm.mu, 0.0)
        _check("lam", tm.lam, 0.0, 1.0)
        _check("nu", tm.nu, 0.0)
        _check("v2", tm.v2, 0.0, 50.0, low_open=False)


def rest_length(alpha_deg, alpha0_deg, r0, eps, max_lengthening=None):
    """Relaxed leg length l(alpha) = r0 + eps (alpha - alpha0) (Eq. 2, eps in m/deg), at most r0 + ``max_lengthening``
    (m) when given: the leg takes off "with a completely straight leg" (ch. II Discussion), so it cannot lengthen
    beyond it (Eq. 2's r_+ = r_E - r0 is the jump's lengthening)."""
    ell = r0 + eps * (np.asarray(alpha_deg) - alpha0_deg)
    return ell if max_lengthening is None else np.minimum(ell, r0 + max_lengthening)


def simulate(model: str = "simple", *, k: float = REF["k"], alpha0_deg: float = REF["alpha0_deg"],
             v0: float = REF["v0"], v0y: float = 0.0, mass: float = REF["mass"], leg_length: float = REF["leg_length"],
             eps: float | None = None, max_lengthening: float | None = None,
             twomass: TwoMass | None = None, rtol: float = 1e-10, atol: float = 1e-12, t_max: float = 1.0,
             n_samples: int = 600) -> SpringMassResult:
    """One contact of a ch. II spring-mass model, integrated with scipy.

    Args:
        model: ``"simple"``, ``"lengthening"`` (leg rest length grows with the leg angle, Eq. 4) or ``"twomass"``
            (visco-elastically coupled wobbling mass, Eqs. 6, 9).
        k: leg stiffness (N/m).
        alpha0_deg: angle of attack (deg) in (0, 90).
        v0: horizontal touch-down velocity (m/s).
        v0y: vertical touch-down velocity (m/s).
        mass: body mass (kg).
        leg_length: leg length at touch-down (m).
        eps: leg lengthening (m/deg); None for Tab. 1's 3.36e-3 (``"lengthening"``, ``"twomass"``) or 0
            (``"simple"``).
        max_lengthening: the most the relaxed leg lengthens (m; None: Eq. 2 unbounded, leglab's default;
            :func:`reference_lengthening` is the Tab. 1 jump's own r_+).
        twomass: the two-mass coupling parameters; None for Tab. 1's.
        rtol, atol: integrator tolerances.
        t_max: longest contact simulated (s).
        n_samples: samples of the returned traces.

    Returns:
        A :class:`~leglab.results.SpringMassResult`.
    """
    eps, tm = _resolved(model, eps, twomass)
    validate_inputs(model, k, alpha0_deg, v0, v0y, mass, leg_length, eps, tm, max_lengthening)
    if model == "twomass":
        return _simulate_twomass(k, alpha0_deg, v0, v0y, mass, leg_length, eps, tm, rtol, atol, t_max, n_samples,
                                 max_lengthening)
    return _simulate_point(model, k, alpha0_deg, v0, v0y, mass, leg_length, eps, rtol, atol, t_max, n_samples,
                           max_lengthening)


def _resolved(model, eps, twomass) -> tuple:
    """(eps, two-mass parameters) as :func:`simulate` takes them: None for Tab. 1's (eps 0 for the simple model)."""
    return (0.0 if model == "simple" else REF["eps"]) if eps is None else eps, twomass or TwoMass()


def check_inputs(model: str = "simple", **kwargs: object) -> None:
    """Check the inputs of one :func:`simulate` call without simulating (searches, sweeps and fits check theirs
    before any work starts).

    Args:
        model: ``"simple"``, ``"lengthening"`` or ``"twomass"``.
        **kwargs: keyword arguments of :func:`simulate`; the others take its defaults.

    Raises:
        ArgumentError: naming the parameter, its value and the valid range, or an unknown parameter.
    """
    import inspect
    try:
        bound = inspect.signature(simulate).bind(model, **kwargs)
    except TypeError as exc:
        raise ArgumentError(f"springmass: {exc}; expected keyword arguments of simulate()") from None
    bound.apply_defaults()
    a = bound.arguments
    eps, tm = _resolved(model, a["eps"], a["twomass"])
    validate_inputs(model, a["k"], a["alpha0_deg"], a["v0"], a["v0y"], a["mass"], a["leg_length"], eps, tm,
                    a["max_lengthening"])


def reference_lengthening() -> float:
    """r_+ = r_E - r0 (m, Eq. 1) of the Tab. 1 jump of the lengthening model: the leg of the mean jump, which takes
    off "with a completely straight leg" (ch. II Discussion); the bound :func:`simulate`'s ``max_lengthening`` takes."""
    r = simulate("lengthening")
    return float(r.rest_length[-1] - r.inputs["leg_length"])


def _leg_angle_deg(x, y):
    return math.degrees(math.atan2(y, -x))


def _simulate_point(model, k, alpha0_deg, v0, v0y, m, r0, eps, rtol, atol, t_max, n, cap=None):
    a0 = math.radians(alpha0_deg)
    y0 = np.array([-r0 * math.cos(a0), r0 * math.sin(a0), v0, v0y])

    def force(s):
        x, y = s[0], s[1]
        r = math.hypot(x, y)
        ell = rest_length(_leg_angle_deg(x, y), alpha0_deg, r0, eps, cap)
        f = k * (ell - r)  # Eq. 5 with the (lengthening) rest length of Eq. 2
        return (f * x / r, f * y / r), f

    def rhs(t, s):
        (fx, fy), _ = force(s)
        return [s[2], s[3], fx / m, fy / m - GRAVITY]

    def liftoff(t, s):
        return force(s)[1] if t > 1e-4 else 1.0
    liftoff.terminal, liftoff.direction = True, -1

    def fall(t, s):
        return s[1] - 0.05 * r0
    fall.terminal = True
    sol = solve_ivp(rhs, (0, t_max), y0, rtol=rtol, atol=atol, events=(liftoff, fall), dense_output=True)
    inputs = dict(k=k, alpha0_deg=alpha0_deg, v0=v0, v0y=v0y, mass=m, leg_length=r0, eps=eps)
    if cap is not None:
        inputs["max_lengthening"] = cap
    return _point_result(model, sol, force, m, inputs, n)


def _point_result(model, sol, force, m, inputs, n):
    took_off = sol.t_events[0].size > 0
    t_end = float(sol.t[-1])
    t = np.linspace(0.0, t_end, n)
    s = sol.sol(t)
    grf = np.array([force(s[:, i])[0] for i in range(n)])
    com, vel = s[:2].T, s[2:4].T
    scalars = takeoff_scalars(took_off, t_end, com[-1], vel[-1])
    r = np.hypot(*com.T)
    ell = np.array([rest_length(_leg_angle_deg(*c), inputs["alpha0_deg"], inputs["leg_length"], inputs["eps"],
                                inputs.get("max_lengthening")) for c in com])
    scalars["max_leg_shortening"] = float(np.max(ell - r))
    scalars["peak_force"] = float(np.max(np.hypot(*grf.T)))
    return SpringMassResult(model=f"springmass/{model}", t=t, grf=grf, com=com, com_velocity=vel, inputs=inputs,
                            leg_length=r, rest_length=ell, **scalars)


def takeoff_scalars(took_off: bool, t_end: float, com, vel) -> dict:
    """The take-off fields of a spring-mass result: contact time (s), distance (m, Eq. A10 from the contact
    point), take-off angle (deg), velocity and COM; all None without take-off."""
    if not took_off:
        return dict(contact_time=None, distance=None, takeoff_angle_deg=None, takeoff_velocity=None, takeoff_com=None)
    dist = forward_distance(com[0], com[1], vel[0], vel[1], GRAVITY)  # Eq. A10, from the contact point (x = 0)
    return dict(contact_time=t_end, distance=dist, takeoff_angle_deg=math.degrees(math.atan2(vel[1], vel[0])),
                takeoff_velocity=vel, takeoff_com=com)


# ---- two-mass model -----------------------------------------------------------------------------
def _simulate_twomass(k, alpha0_deg, v0, v0y, m, r0, eps, tm, rtol, atol, t_max, n, cap=None):
    m1 = m / (1.0 + tm.mu)
    m2 = m - m1
    r2 = tm.lam * r0
    g = GRAVITY
    # rod angle theta from +x (CCW); the leg angle to the ground behind is alpha = pi - theta
    th0 = math.pi - math.radians(alpha0_deg)
    er = np.array([math.cos(th0), math.sin(th0)])
    et = np.array([-math.sin(th0), math.cos(th0)])
    v1 = np.array([v0, v0y])
    a2 = math.radians(tm.alpha_v2_deg)
    v2 = tm.v2 * np.array([math.cos(a2), -math.sin(a2)])
    dth = float(v1 @ et) / r0
    state0 = np.array([r0, th0, 0.0, 0.0, float(v1 @ er), dth, float(v2 @ er), float(v2 @ et) - dth * r2])

    def parts(s):
        r1, th, dq, ds, dr1, w, ddq, dds = s
        alpha_deg = 180.0 - math.degrees(th)
        f_leg = k * (rest_length(alpha_deg, alpha0_deg, r0, eps, cap) - r1)
        fq = contact.coupling_force(dq, ddq, tm.c, tm.d, tm.nu)
        fs = contact.coupling_force(ds, dds, tm.c, tm.d, tm.nu)
        return f_leg, fq, fs

    def rhs(t, s):
        r1, th, dq, ds, dr1, w, ddq, dds = s
        f_leg, fq, fs = parts(s)
        a = r2 + dq
        # Eq. 8b: the coupling acts on the rod at m2's position (a, ds) in the rod frame
        dw = -(a * fs - ds * fq) / (m1 * r1 * r1) - (2 * dr1 * w + g * math.cos(th)) / r1
        ddr1 = w * w * r1 + f_leg / m1 - g * math.sin(th)                                  # Eq. 8a
        dddq = ds * dw + a * w * w + 2 * dds * w + fq / m2 - g * math.sin(th)              # Eq. 8c, exact
        ddds = -a * dw + ds * w * w - 2 * ddq * w + fs / m2 - g * math.cos(th)             # Eq. 8d, exact
        return [dr1, w, ddq, dds, ddr1, dw, dddq, ddds]

    def kin(s):
        r1, th, dq, ds, dr1, w, ddq, dds = s
        er = np.array([math.cos(th), math.sin(th)])
        et = np.array([-math.sin(th), math.cos(th)])
        p1, p2 = r1 * er, (r2 + dq) * er + ds * et
        v1 = dr1 * er + r1 * w * et
        v2 = ddq * er + dds * et + w * ((r2 + dq) * et - ds * er)
        return p1, p2, v1, v2

    def grf(t, s):
        d = rhs(t, s)
        r1, th, dq, ds, dr1, w, ddq, dds = s
        _, fq, fs = parts(s)
        er = np.array([math.cos(th), math.sin(th)])
        et = np.array([-math.sin(th), math.cos(th)])
        acc1 = (d[4] - r1 * w * w) * er + (r1 * d[5] + 2 * dr1 * w) * et
        acc2 = (fq / m2 - g * math.sin(th)) * er + (fs / m2 - g * math.cos(th)) * et
        return m1 * acc1 + m2 * acc2 + np.array([0.0, m * g])

    def liftoff(t, s):
        # the foot leaves the ground when the leg spring relaxes or when the ground would have to pull: the massless
        # rod passes the coupling forces on to the ground, and these pull it down in the last ~10 ms before the
        # spring relaxes (leglab <= 0.3.0 ended contact at the spring only: F_y reached -154 N, ch. II Fig. 8A)
        return min(parts(s)[0], grf(t, s)[1]) if t > 1e-4 else 1.0
    liftoff.terminal, liftoff.direction = True, -1

    sol = solve_ivp(rhs, (0, t_max), state0, rtol=rtol, atol=atol, events=liftoff, dense_output=True)
    took_off = sol.t_events[0].size > 0
    t_end = float(sol.t[-1])
    t = np.linspace(0.0, t_end, n)
    S = sol.sol(t)
    force = np.array([grf(t[i], S[:, i]) for i in range(n)])
    pos, vel, p1s, p2s = [], [], [], []
    for i in range(n):
        p1, p2, v1_, v2_ = kin(S[:, i])
        pos.append((m1 * p1 + m2 * p2) / m), vel.append((m1 * v1_ + m2 * v2_) / m)
        p1s.append(p1), p2s.append(p2)
    com, cvel = np.array(pos), np.array(vel)
    scalars = takeoff_scalars(took_off, t_end, com[-1], cvel[-1])
    r1 = S[0]
    ell = rest_length(180.0 - np.degrees(S[1]), alpha0_deg, r0, eps, cap)
    scalars["max_leg_shortening"] = float(np.max(ell - r1))
    scalars["peak_force"] = float(np.max(np.hypot(*force.T)))
    res = SpringMassResult(model="springmass/twomass", t=t, grf=force, com=com, com_velocity=cvel,
                           inputs=dict(k=k, alpha0_deg=alpha0_deg, v0=v0, v0y=v0y, mass=m, leg_length=r0, eps=eps,
                                       twomass=asdict(tm), **({} if cap is None else {"max_lengthening": cap})),
                           m1=np.array(p1s), m2=np.array(p2s), dq=S[2], ds=S[3], r1=r1, rest_length=ell, **scalars)
    if took_off:
        passive, active = grf_peaks(t, force[:, 1], t_end)
        res.passive_peak, res.passive_peak_time = passive.value, passive.time
        res.active_peak, res.active_peak_time = active.value, active.time
        res.passive_momentum_share = passive_momentum_share(res)
    return res


def passive_momentum_share(result: SimulationResult) -> float | None:
    """Share of the vertical impulse delivered before the minimum between passive and active peak (None without two
    peaks: no passive peak, or no active peak that rises clearly above the trough, :func:`leglab.physics.grf.grf_peaks`)."""
    t, fy = result.t, result.grf[:, 1]
    t_c = result.contact_time
    passive, active = grf_peaks(t, fy, t_c)
    if passive.time is None or active.time is None:
        return None
    sel = (t >= passive.time) & (t <= active.time)
    t_min = t[sel][np.argmin(fy[sel])]
    early = t <= t_min
    return float(np.trapezoid(fy[early], t[early]) / np.trapezoid(fy, t))
