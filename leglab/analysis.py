"""Analyses shared by all models (thesis ch. II and ch. V definitions).  No simulation here.

Conventions: joint angles as inner angles (ankle phi12 = pi + theta_ankle, knee phi23 = pi - theta_knee,
hip phi34 = pi + theta_hip, VSB joint angles theta); joint torques M_ij positive when they extend the
joint; flexion Delta phi = phi0 - phi positive.
"""
from __future__ import annotations

import numpy as np

from leglab.physics import grf as _grf
from leglab.physics.grf import Peak, grf_peaks  # noqa: F401  (part of this module's API)
from leglab.results import SimulationResult


def contact_phase(result: SimulationResult) -> tuple[np.ndarray, float]:
    """The samples of a result in ground contact.

    Args:
        result: a result with ``contact_time`` or ``takeoff_time``.

    Returns:
        (mask of the samples with t <= the contact / take-off time, that time in s).

    Raises:
        ValueError: the result has no take-off.
    """
    t_c = getattr(result, "contact_time", None) or getattr(result, "takeoff_time", None)
    if t_c is None:
        raise ValueError("result has no take-off; contact-phase analyses need a completed stance")
    return result.t <= t_c + 1e-12, float(t_c)


#: the long jumper's passive peak is searched up to this time after touch-down (thesis ch. V Results; defined in
#: leglab.physics.grf with the peak definition)
PASSIVE_PEAK_UNTIL = _grf.PASSIVE_PEAK_UNTIL


def leg_length(result: SimulationResult) -> np.ndarray:
    """Leg length l(t): distance of the ball (or toe) to the COM (thesis ch. II, ch. V)."""
    ball = getattr(result, "ball", None)
    base = np.zeros_like(result.com) if ball is None else ball
    return np.hypot(*(result.com - base).T)


def rest_length(t, length, t_contact):
    """l0(t): rest length linear in time from the touch-down to the take-off length (ch. V, ch. II Eq. 2)."""
    l_td = length[0]
    l_to = np.interp(t_contact, t, length)
    return l_td + (l_to - l_td) * np.clip(t / t_contact, 0.0, 1.0)


def leg_stiffness(result: SimulationResult):
    """(t, k_LEG(t) = |F_G| / (l0 - l), ch. V Eq. 2) over the contact phase."""
    mask, t_c = contact_phase(result)
    t = result.t[mask]
    length = leg_length(result)[mask]
    shortening = rest_length(t, length, t_c) - length
    force = np.hypot(*result.grf[mask].T)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(shortening > 1e-6, force / shortening, np.nan)
    return t, k, shortening


def active_stiffness(result: SimulationResult, window=(0.3, 0.9)):
    """k_ACT = mean k_LEG over 0.3-0.9 t_C and STV = SD / mean (ch. V Eq. 3)."""
    _, t_c = contact_phase(result)
    t, k, _ = leg_stiffness(result)
    sel = (t >= window[0] * t_c) & (t <= window[1] * t_c) & np.isfinite(k)
    if not np.any(sel):
        return None, None
    mean = float(np.mean(k[sel]))
    return mean, float(np.std(k[sel]) / mean)


def inner_angles(joint_angles) -> np.ndarray:
    """(ankle phi12, knee phi23, hip phi34) in rad from VSB joint angles (toe/ball, ankle, knee, hip)."""
    th = np.asarray(joint_angles)
    return np.column_stack([np.pi + th[:, 1], np.pi - th[:, 2], np.pi + th[:, 3]])


def extensor_torques(joint_torques) -> np.ndarray:
    """(M12, M23, M34) extensor-positive from VSB generalised joint torques."""
    tq = np.asarray(joint_torques)
    return np.column_stack([tq[:, 1], -tq[:, 2], tq[:, 3]])


def joint_stiffness(result: SimulationResult):
    """(t, c_ij(t) = M_ij / (phi0_ij - phi_ij), ch. V Eq. 4) for ankle, knee, hip; phi0 linear in time
    between the touch-down and take-off angles."""
    mask, t_c = contact_phase(result)
    t = result.t[mask]
    phi = inner_angles(result.joint_angles[mask])
    torque = extensor_torques(result.joint_torques[mask])
    phi_to = np.array([np.interp(t_c, t, phi[:, j]) for j in range(3)])
    phi0 = phi[0] + (phi_to - phi[0]) * np.clip(t / t_c, 0, 1)[:, None]
    dphi = phi0 - phi
    with np.errstate(divide="ignore", invalid="ignore"):
        c = np.where(np.abs(dphi) > np.radians(0.5), torque / dphi, np.nan)
    return t, c


def stiffness_ratio(result: SimulationResult):
    """(t, R_C(t) = c12 / c23, ch. V Eq. 5)."""
    t, c = joint_stiffness(result)
    with np.errstate(divide="ignore", invalid="ignore"):
        return t, c[:, 0] / c[:, 1]


def flexion(result: SimulationResult):
    """Maximal ankle and knee flexion (deg) from touch-down during contact."""
    mask, _ = contact_phase(result)
    phi = np.degrees(inner_angles(result.joint_angles[mask]))
    return float(phi[0, 0] - phi[:, 0].min()), float(phi[0, 1] - phi[:, 1].min())


def muscle_peaks(result: SimulationResult):
    """{muscle: (peak F_SE in N, time / t_C)} over the contact phase."""
    mask, t_c = contact_phase(result)
    out = {}
    for m, f in result.fse.items():
        k = int(np.argmax(f[mask]))
        out[m] = (float(f[mask][k]), float(result.t[mask][k] / t_c))
    return out


#: net CE extension has begun when l_CE exceeds its touch-down length by this much (m): 0.1 mm, far above the
#: integration error of l_CE and far below the 1.5-2 cm the fibres extend (ch. V Results, Fig. 6)
CE_EXTENSION_THRESHOLD = 1e-4


def ce_extension_onsets(result: SimulationResult, threshold: float = CE_EXTENSION_THRESHOLD) -> dict:
    """{muscle: the first time (s) in contact its CE is longer than at touch-down by ``threshold``, or None}.

    Ch. V Fig. 6: "In SOL, VAS and RF extension of the muscle fibres was delayed by about 20 - 30 ms"; the text adds
    that VAS's fibres were shortening during the first 20 ms (Fig. 7 paragraph), so the delay is read as the time until
    the fibres are longer than at touch-down (net extension), not until any lengthening velocity."""
    mask, _ = contact_phase(result)
    t = result.t[mask]
    out = {}
    for m, lce in result.lce.items():
        k = np.flatnonzero(lce[mask] > lce[mask][0] + threshold)
        out[m] = float(t[k[0]]) if k.size else None
    return out


def force_decomposition(result: SimulationResult, chain, ball_acceleration: bool = True):
    """Ch. V Fig. 4: vertical GRF recomputed from the simulated (phi, phi') with either
    only the muscle torques (M01 = 0 and ball acceleration 0: 'muscle') or only the ball torque and the
    ball acceleration (M12 = M23 = M34 = 0: 'no muscle'; without ``ball_acceleration`` the ball torque M01 alone).
    The ball acceleration is MuJoCo's own (``result.coordinate_accelerations`` of ball_x, ball_z), not a numerical
    derivative: with it the chain's inverse dynamics of all recorded forces gives back the recorded GRF to 1e-8 N
    (tests/test_mechanics_definitions.py), where np.gradient of the ball velocity is up to kN off at the impact.
    Rigid model only.  Returns (t, F_muscle, F_no_muscle).
    """
    mask, _ = contact_phase(result)
    if result.coordinate_accelerations is None:
        raise ValueError("force_decomposition needs the recorded accelerations (coordinate_accelerations) of a "
                         "MuJoCo long jump")
    t = result.t[mask]
    theta = result.joint_angles[mask]
    dtheta = result.joint_velocities[mask]
    torques = result.joint_torques[mask]
    ball_torque = result.ball_torque[mask]
    acc = result.coordinate_accelerations[mask, 0:2] if ball_acceleration else np.zeros((t.size, 2))
    f_mus, f_pas = np.empty(t.size), np.empty(t.size)
    for k in range(t.size):
        phi, dphi = np.cumsum(theta[k]), np.cumsum(dtheta[k])
        tq = torques[k].copy()
        tq[0] = 0.0
        dd = chain.accelerations(phi, dphi, tq)
        f_mus[k] = chain.base_reaction(phi, dphi, dd)[1]
        tp = np.array([ball_torque[k], 0.0, 0.0, 0.0])
        dd = chain.accelerations(phi, dphi, tp, base_acc=acc[k])
        f_pas[k] = chain.base_reaction(phi, dphi, dd, base_acc=acc[k])[1]
    return t, f_mus, f_pas


#: |M01| (N m) above which the heel counts as loaded (numerical noise of the fixation limit is far below)
HEEL_LOAD_THRESHOLD = 1.0


def heel_load_intervals(result: SimulationResult, threshold: float = HEEL_LOAD_THRESHOLD) -> list:
    """When the heel carries load: M01 < -threshold, M01 the heel's external moment about the ball (thesis ch. V
    Methods, Fig. 4), recorded as ``result.ball_torque`` by the long jumper.  The heel is a unilateral constraint
    (ch. V Methods): it can lift off and strike again, so the answer is every loaded interval, not a first and last time.

    Args:
        result: a long-jump take-off.
        threshold: moment (N m) below which the heel counts as loaded.

    Returns:
        [[start, end], ...] (s): the first and last loaded sample of each run of loaded samples in contact, in
        time order; [] if the heel never carries load.
    """
    mask, _ = contact_phase(result)
    t = result.t[mask]
    loaded = np.concatenate([[False], result.ball_torque[mask] < -threshold, [False]])
    edges = np.flatnonzero(np.diff(loaded.astype(np.int8)))
    return [[float(t[a]), float(t[b - 1])] for a, b in zip(edges[::2], edges[1::2])]


def passive_fx_fy_ratio(result: SimulationResult):
    """|F_X| / F_Y at the passive peak (the GRF's direction during heel strike; ch. II Fig. 8B), or None."""
    _, t_c = contact_phase(result)
    passive, _ = grf_peaks(result.t, result.grf[:, 1], t_c, passive_until=PASSIVE_PEAK_UNTIL)
    if passive.time is None:
        return None
    k = int(np.argmin(np.abs(result.t - passive.time)))
    return float(abs(result.grf[k, 0]) / result.grf[k, 1])


def foot_vertical_displacement(result: SimulationResult) -> float:
    """Largest downward displacement (m) of the ball of the foot during contact (thesis ch. V: ~7 cm, rigid)."""
    mask, _ = contact_phase(result)
    return float(-np.min(result.ball[mask, 1]))


def summary(result: SimulationResult) -> dict:
    """Headline numbers of a stance (thesis ch. II, V definitions), JSON-safe.

    Args:
        result: a completed stance (a result with a contact or take-off time).

    Returns:
        {contact_time_s, passive_peak_N, passive_peak_time_s, active_peak_N, active_peak_time_s, k_leg_N_per_m,
        k_act_N_per_m, stv, knee/ankle flexion (deg), muscle peaks, R_C ...}; the keys a model cannot give are
        left out or None.
    """
    _, t_c = contact_phase(result)
    until = PASSIVE_PEAK_UNTIL if result.model == "longjump" else None
    passive, active = grf_peaks(result.t, result.grf[:, 1], t_c, passive_until=until)
    k_act, stv = active_stiffness(result)
    out = dict(contact_time_s=t_c, passive_peak_N=passive.value, passive_peak_time_s=passive.time,
               active_peak_N=active.value, active_peak_time_s=active.time, k_act_N_per_m=k_act, stv=stv)
    if result.joint_torques is not None:
        ank, knee = flexion(result)
        t, rc = stiffness_ratio(result)
        act = (t >= 0.3 * t_c) & (t <= 0.9 * t_c) & np.isfinite(rc)
        out.update(ankle_flexion_deg=ank, knee_flexion_deg=knee,
                   rc_active_range=[float(np.nanmin(rc[act])), float(np.nanmax(rc[act]))] if np.any(act) else None,
                   muscle_peaks={m: {"force_N": f, "time_rel": tr} for m, (f, tr) in muscle_peaks(result).items()})
    return out
