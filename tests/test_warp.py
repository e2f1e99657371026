"""leglab's muscle on MuJoCo Warp (issue 33): the Warp laws against the numba ones on every branch, and the Warp batch
against CPU MuJoCo on the stored optimum and 100 random onset sets, on Warp's CPU device (no GPU needed).

Measured with mujoco 4.1.0, mujoco-warp 4.1.0, warp-lang 1.20.1 (the lock).  Skipped, naming the install command,
where MuJoCo Warp is not installed (CI installs the ``warp`` extra)."""
import mujoco
import numpy as np
import pytest

from leglab.jumpers.longjump import warp_batch
from leglab.jumpers.longjump.batch import MujocoBatch
from leglab.jumpers.longjump.model import MUSCLES
from leglab.jumpers.longjump.onsets import stored_optimum
from leglab.jumpers.longjump.run import LongJumpRun, preactivation_limits
from leglab.physics import contact, params
from leglab.physics import muscle as mus
from leglab.physics.grf import grf_peaks
from leglab.physics.longjumper import LongJumper
from leglab.results import DIVERGED, INFEASIBLE, NO_TAKEOFF, TOOK_OFF
from leglab.sim import engine, passive
from leglab.util.errors import InfeasibleTouchdown

# one xdist worker runs the module (its rollout fixture is built once; the Warp kernels compile once)
pytestmark = [pytest.mark.skipif(not warp_batch.available(), reason=f"MuJoCo Warp not installed: {warp_batch.INSTALL}"),
              pytest.mark.xdist_group("warp")]
if warp_batch.available():
    import warp as wp

    from leglab.sim import warp_law as law
    wp.config.log_level = wp.LOG_WARNING

EPS32 = float(np.finfo(np.float32).eps)


# ---- the laws, branch by branch -----------------------------------------------------------------------------
def _rows():
    """One MTC parameter row per force-velocity version (VSB §5B 1993, §5C 2003)."""
    return np.array([mus.parameter_vector(1500.0, 0.09, 0.25, params.VARIANTS[v]) for v in ("vansoest1993",
                                                                                          "casius2013")])


if warp_batch.available():
    @wp.kernel
    def _fv_kernel(p: wp.array2d(dtype=float), row: wp.array(dtype=int), inverse: wp.array(dtype=int),
                   x: wp.array(dtype=float), q: wp.array(dtype=float), l_rel: wp.array(dtype=float),
                   out: wp.array(dtype=float)):
        k = wp.tid()
        if inverse[k] != 0:
            out[k] = law.ce_velocity(p, row[k], x[k], q[k], l_rel[k])
        else:
            out[k] = law.ce_force(p, row[k], x[k], q[k], l_rel[k])

    @wp.kernel
    def _mtc_kernel(p: wp.array2d(dtype=float), row: wp.array(dtype=int), l_mtc: wp.array(dtype=float),
                    gamma: wp.array(dtype=float), lce: wp.array(dtype=float), v_mtc: wp.array(dtype=float),
                    out: wp.array2d(dtype=float)):
        k = wp.tid()
        i = row[k]
        out[k, 0] = law.mtc_se_force(p, i, l_mtc[k], lce[k])
        out[k, 1] = law.mtc_pe_force(p, i, lce[k])
        out[k, 2] = law.mtc_active_state(p, i, gamma[k], lce[k])
        out[k, 3] = law.mtc_lce_rate(p, i, l_mtc[k], gamma[k], lce[k])
        out[k, 4] = law.rigid_force(p, i, l_mtc[k], v_mtc[k], gamma[k])
        out[k, 5] = law.force_length(lce[k] / p[i, law.P_LOPT], p[i, law.P_WIDTH])

    @wp.kernel
    def _contact_kernel(a: wp.array2d(dtype=float), out: wp.array2d(dtype=float)):
        k = wp.tid()
        fx, fy = law.ball_contact_force(a[k, 0], a[k, 1], a[k, 2], a[k, 3], a[k, 4], a[k, 5], a[k, 6], a[k, 7],
                                        a[k, 8], a[k, 9])
        out[k, 0] = fx
        out[k, 1] = fy
        f, rate = law.ball_friction_force(a[k, 10], a[k, 11], a[k, 0], a[k, 12], a[k, 1], a[k, 2], a[k, 4], a[k, 8],
                                          a[k, 9], a[k, 13])
        out[k, 2] = f
        out[k, 3] = rate
        out[k, 4] = law.heel_pad_force(a[k, 14], a[k, 15], a[k, 16], a[k, 17], a[k, 7])
        out[k, 5] = law.coupling_force(a[k, 18], a[k, 19], a[k, 20], a[k, 21], a[k, 22])


def _agree(y32, y64, label, scale, cond=1.0):
    """float32 against float64 at the same (float32) inputs: within 256 float32 ulps of the larger of the value and
    ``scale`` (the law's typical magnitude, where a value passes through zero), times ``cond``, the condition number of
    a difference the law takes of its inputs (the SE stretch l_MTC - l_CE - L_SE,0); NaN where the numba law gives
    NaN."""
    y32, y64 = np.asarray(y32, float), np.asarray(y64, float)
    assert np.array_equal(np.isnan(y32), np.isnan(y64)), f"{label}: NaN in one law only"
    ok = ~np.isnan(y64)
    err = np.abs(y32[ok] - y64[ok]) / (np.maximum(np.abs(y64[ok]), scale) * np.broadcast_to(cond, y64.shape)[ok])
    assert err.max() < 256 * EPS32, f"{label}: worst relative difference {err.max():.3g} at {np.argmax(err)}"
    return err.max()


def _branch_2003_inverse(p, f, q, l_rel):
    fl = mus.k_force_length(l_rel, p[mus.P_WIDTH])
    a, b, s_lin = mus.k_fv2003_coeffs(q, fl, l_rel, p[mus.P_AREL], p[mus.P_BREL], p[mus.P_SLOPFAC],
                                      p[mus.P_VFACTMIN], p[mus.P_Q0], p[mus.P_QCRIT], p[mus.P_WIDTH])
    if f < 0:
        return "f<0"
    degenerate = b / (q * (fl + a)) > s_lin
    return ("degenerate " if degenerate else "") + ("concentric" if f <= q * fl else "eccentric")


def _branch_1993(p, x, q, l_rel, inverse):
    fl = mus.k_force_length(l_rel, p[mus.P_WIDTH])
    a, vf, kk, n_star, v_star = mus.k_fv1993_coeffs(q, fl, l_rel, p[mus.P_AREL], p[mus.P_BREL], p[mus.P_FASYM],
                                                    p[mus.P_SLOPFAC], p[mus.P_SLIN], p[mus.P_QCRIT])
    if inverse:
        n = x / q
        return "concentric" if n <= fl else "eccentric" if n < n_star else "linear"
    return "concentric" if x <= 0 else "eccentric" if x < v_star else "linear"


def test_the_force_velocity_laws_agree_with_numba_on_every_branch():
    """Both versions, both directions: the Warp functions give the numba law's value to float32 precision on every
    branch (each branch is visited by at least 20 samples)."""
    p = _rows()
    grid_q = np.array([0.006, 0.02, 0.1, 0.25, 0.29, 0.31, 0.5, 0.8, 0.99])
    grid_l = np.array([0.45, 0.7, 0.95, 1.0, 1.05, 1.3, 1.55])
    cases = []
    for row in (0, 1):
        for inverse, xs in ((1, np.r_[np.linspace(-0.2, 1.9, 85), np.linspace(0.0, 0.02, 41)]),
                           (0, np.linspace(-9.0, 6.0, 91))):
            for q in grid_q:
                for lr in grid_l:
                    for x in xs:
                        cases.append((row, inverse, x, q, lr))
    c = np.array(cases)
    row, inverse = c[:, 0].astype(np.int32), c[:, 1].astype(np.int32)
    x, q, lr = (c[:, k].astype(np.float32) for k in (2, 3, 4))
    if np.any((row == 0) & (inverse == 1) & (x < 0)):   # the 1993 law has no f < 0 branch: f = max(...) >= 0
        keep = ~((row == 0) & (inverse == 1) & (x < 0))
        row, inverse, x, q, lr = row[keep], inverse[keep], x[keep], q[keep], lr[keep]
    out = wp.zeros(x.size, dtype=float, device="cpu")
    wp.launch(_fv_kernel, dim=x.size, device="cpu",
              inputs=[wp.array(p.astype(np.float32), dtype=float, device="cpu"),
                      *(wp.array(a, device="cpu") for a in (row, inverse, x, q, lr))], outputs=[out])
    y32 = out.numpy()
    y64 = np.array([mus.k_ce_velocity(p[r], float(xx), float(qq), float(ll)) if inv else
                    mus.k_ce_force(p[r], float(xx), float(qq), float(ll))
                    for r, inv, xx, qq, ll in zip(row, inverse, x, q, lr)])
    seen = {}
    for k in range(x.size):
        pk = p[row[k]]
        if row[k] == 1:
            b = _branch_2003_inverse(pk, x[k], q[k], lr[k]) if inverse[k] else None
        else:
            b = _branch_1993(pk, float(x[k]), float(q[k]), float(lr[k]), inverse[k])
        key = (int(row[k]), int(inverse[k]), b)
        seen.setdefault(key, []).append(k)
    for key, idx in seen.items():
        assert len(idx) >= 20, f"branch {key} visited by {len(idx)} samples only"
        _agree(y32[idx], y64[idx], f"force-velocity {key}", scale=1.0)
    want = {(1, 1, b) for b in ("f<0", "concentric", "eccentric", "degenerate concentric", "degenerate eccentric")}
    want |= {(0, inv, b) for inv in (0, 1) for b in ("concentric", "eccentric", "linear")}
    assert want <= set(seen)


def test_the_elastic_elements_activation_and_mtc_rate_agree_with_numba():
    """SE (slack and stretched), PE (slack and stretched), force-length, Hatze's active state (inside and outside
    (0, k) l_opt: NaN in both), the CE rate of the whole MTC and the rigid tendon's force, both versions."""
    p = _rows()
    rng = np.random.default_rng(3)
    n = 4000
    row = rng.integers(0, 2, n).astype(np.int32)
    lce = rng.uniform(0.02, 0.30, n).astype(np.float32)          # l_rel 0.2 .. 3.3: PE slack and stretched, NaN rho
    l_mtc = (lce + 0.25 + rng.uniform(-0.01, 0.02, n)).astype(np.float32)   # SE slack and up to 2 F_MAX
    gamma = np.exp(rng.uniform(np.log(1e-6), np.log(5e3), n)).astype(np.float32)
    v_mtc = rng.uniform(-1.0, 0.5, n).astype(np.float32)
    out = wp.zeros((n, 6), dtype=float, device="cpu")
    wp.launch(_mtc_kernel, dim=n, device="cpu",
              inputs=[wp.array(p.astype(np.float32), dtype=float, device="cpu"),
                      *(wp.array(a, device="cpu") for a in (row, l_mtc, gamma, lce, v_mtc))], outputs=[out])
    y32 = out.numpy()
    y64 = np.empty((n, 6))
    for k in range(n):
        pk = p[row[k]]
        lm, g, lc, v = float(l_mtc[k]), float(gamma[k]), float(lce[k]), float(v_mtc[k])
        fse, fpe = mus.mtc_forces(pk, lm, lc)
        dg, dl, _ = mus.mtc_derivatives(pk, lm, g, lc, 0.5)
        y64[k] = (fse, fpe, mus.mtc_active_state(pk, g, lc), dl, passive.rigid_force(pk, lm, v, g),
                  mus.k_force_length(lc / pk[mus.P_LOPT], pk[mus.P_WIDTH]))
    fmax = p[0, mus.P_FMAX]
    assert np.mean(y64[:, 0] == 0) > 0.1 and np.mean(y64[:, 0] > 0) > 0.5       # SE slack and stretched
    assert np.mean(y64[:, 1] == 0) > 0.1 and np.mean(y64[:, 1] > 0) > 0.1       # PE slack and stretched
    assert np.isnan(y64[:, 2]).any() and (~np.isnan(y64[:, 2])).mean() > 0.5    # outside and inside Hatze's range
    stretch = l_mtc.astype(float) - lce - p[row, mus.P_LSE0]
    cond = np.maximum(1.0, l_mtc / np.maximum(np.abs(stretch), 1e-9))   # F_SE's and the CE rate's, none elsewhere
    for col, label, scale, c in ((0, "F_SE", fmax, cond), (1, "F_PE", fmax, 1.0), (2, "q", 1.0, 1.0),
                                 (3, "l_CE rate", 1.0, cond), (4, "rigid F", fmax, 1.0), (5, "f_L", 1.0, 1.0)):
        _agree(y32[:, col], y64[:, col], label, scale, c)


def test_the_world_status_codes_are_the_kernels():
    from leglab.sim import warp_callbacks as wcb
    assert (int(wcb.RUNNING), int(wcb.TOOK_OFF), int(wcb.NO_TAKEOFF), int(wcb.DIVERGED)) == (
        warp_batch.RUNNING, warp_batch.TOOK_OFF_CODE, warp_batch.NO_TAKEOFF_CODE, warp_batch.DIVERGED_CODE)


def test_the_contact_laws_agree_with_numba():
    """Ball contact (above ground, below, the floored pull), friction (mu < 0 unbounded, sticking, slipping both
    ways), heel pad (unloaded, compressing, releasing to the floor) and the wobbling-mass coupling."""
    rng = np.random.default_rng(5)
    n = 3000
    a = np.zeros((n, 23))
    a[:, 0] = rng.uniform(-0.02, 0.02, n)          # dx
    a[:, 1] = rng.uniform(-2, 2, n)                # vx
    a[:, 2] = rng.uniform(-0.03, 0.005, n)         # dy
    a[:, 3] = rng.uniform(-3, 3, n)                # vy
    a[:, 4:10] = (2e8, 1.2e9, 3.0, 1.0, 1.0, 0.004)
    a[:, 10] = rng.uniform(-3000, 3000, n)         # fx trial
    a[:, 11] = rng.uniform(-100, 5000, n)          # fy
    a[:, 12] = rng.uniform(-0.01, 0.01, n)         # anchor
    a[:, 13] = np.where(rng.random(n) < 0.15, -1.0, 0.8)   # mu
    a[:, 14] = rng.uniform(-0.005, 0.015, n)       # heel depth
    a[:, 15] = rng.uniform(-3, 1, n)               # heel rate
    a[:, 16:18] = (5e6, 2.0)
    a[:, 18] = rng.uniform(-0.02, 0.02, n)         # coupling delta
    a[:, 19] = rng.uniform(-1, 1, n)
    a[:, 20:23] = (1e7, 3e5, 3.0)
    a32 = a.astype(np.float32)
    out = wp.zeros((n, 6), dtype=float, device="cpu")
    wp.launch(_contact_kernel, dim=n, device="cpu", inputs=[wp.array(a32, dtype=float, device="cpu")], outputs=[out])
    y32 = out.numpy()
    b = a32.astype(float)
    y64 = np.empty((n, 6))
    for k in range(n):
        r = b[k]
        y64[k, :2] = contact.ball_contact_force(*r[:10])
        y64[k, 2:4] = contact.ball_friction_force(r[10], r[11], r[0], r[12], r[1], r[2], r[4], r[8], r[9], r[13])
        y64[k, 4] = contact.heel_pad_force(r[14], r[15], r[16], r[17], r[7])
        y64[k, 5] = contact.coupling_force(r[18], r[19], r[20], r[21], r[22])
    slip = np.abs(b[:, 10]) > b[:, 13] * b[:, 11]
    assert ((y64[:, 1] == 0) & (b[:, 2] < 0)).any() and (y64[:, 1] > 0).any()       # floored pull, and pressing
    assert (slip & (b[:, 13] > 0) & (b[:, 11] > 0) & (b[:, 10] > 0)).any()
    assert (slip & (b[:, 13] > 0) & (b[:, 11] > 0) & (b[:, 10] < 0)).any()
    assert (~slip & (b[:, 11] > 0)).any() and (y64[:, 4] == 0).sum() > 100 and (y64[:, 4] > 0).sum() > 100
    for col, label, scale in ((0, "ball F_X", 1e3), (1, "ball F_Y", 1e3), (2, "friction F_X", 1e3),
                              (3, "anchor rate", 1.0), (4, "heel pad", 1e3), (5, "coupling", 1e2)):
        _agree(y32[:, col], y64[:, col], label, scale)


# ---- the long jump on Warp's CPU device against CPU MuJoCo ----------------------------------------------------
N_RANDOM = 100


def _random_rows(jumper, n, seed=11):
    """The stored optimum, then ``n`` random onset sets with a feasible touch-down state (seeded)."""
    limits = preactivation_limits(jumper)
    rng = np.random.default_rng(seed)
    rows = [[stored_optimum(jumper.wobbling)[m] for m in MUSCLES]]
    run = LongJumpRun(jumper)
    while len(rows) < n + 1:
        o = {m: (-rng.uniform(0.0, 0.999 * limits[m]) if rng.random() < 0.4 else rng.uniform(0.0, 0.12))
             for m in MUSCLES}
        run.set_onsets(o)
        try:
            run.reset()
        except InfeasibleTouchdown:
            continue
        rows.append([o[m] for m in MUSCLES])
    return np.array(rows)


@pytest.fixture(scope="module")
def batch():
    jumper = LongJumper()
    rows = _random_rows(jumper, N_RANDOM)
    infeasible = np.array(rows[:3])
    infeasible[2, 0] = -1.0     # SOL fully preactivated: no touch-down fibre state (checked below)
    rows = np.vstack([rows, infeasible[2:]])
    wb = warp_batch.WarpBatch(jumper, device="cpu")
    return jumper, rows, wb, wb.rollout(rows, grf=True)


@pytest.mark.slow
def test_the_stored_optimum_and_100_random_sets_jump_as_in_cpu_mujoco(batch):
    """Distance within 1 mm and contact time within one step (0.2 ms) of CPU MuJoCo (float64) for every set; the
    statuses are the same, the infeasible set is refused as on the CPU.  Measured: at most 0.11 mm, median 0.015."""
    jumper, rows, wb, r = batch
    cpu = MujocoBatch(jumper).outcomes(rows, 2)
    assert [o.status for o in r.outcomes] == [o.status for o in cpu]
    assert r.outcomes[-1].status == INFEASIBLE and sum(o.status == TOOK_OFF for o in cpu) >= N_RANDOM - 5
    dd = np.array([abs(a.distance - b.distance) for a, b in zip(r.outcomes, cpu) if b.distance is not None])
    dt = np.array([abs(a.contact_time - b.contact_time) for a, b in zip(r.outcomes, cpu) if b.status == TOOK_OFF])
    assert dd.size >= N_RANDOM - 5
    assert dd.max() < 1e-3, f"worst distance difference {dd.max() * 1e3:.3f} mm"
    assert dt.max() < jumper.timestep
    assert r.outcomes[0].distance == pytest.approx(cpu[0].distance, abs=1e-3)


@pytest.mark.slow
def test_the_grf_and_its_peaks_follow_cpu_mujoco_within_one_percent(batch):
    """The passive and active peaks (thesis ch. V definitions) within 1 % and two samples, present in both or in
    neither; every sample of F_Y within 1 % of the jump's peak of the CPU's F_Y over that sample and its neighbours.

    The neighbours are needed where the heel fixation engages: F_Y steps by up to 140 N within one sample there, and
    the step lands one sample apart (measured 1.5 % sample to sample; 0.06 % elsewhere).  A peak more than 1 % apart
    must be ill-conditioned in CPU MuJoCo itself: it must lie within 1 % of the range the CPU's peak spans when the
    touch-down velocities and activations are perturbed by 1e-5 relative (float64; six seeded draws), less than the
    float32 trajectory's own deviation from the CPU's (measured 1e-5 to 1e-4 relative in qvel and act over the contact),
    and at most two sets may need this.  Measured: one set of 100, a 685 N active peak right after the heel
    re-engages, 2.4 % apart on Warp; perturbed CPU runs span 678-703 N.  All other peaks within 0.05 %."""
    jumper, rows, wb, r = batch
    b, conditioned = 0, []
    for ok, row in zip(r.valid, rows):
        if not ok:
            continue
        onsets = dict(zip(MUSCLES, row))
        res = LongJumpRun(jumper, onsets).run()
        fy_w = r.grf[b, :, 1].astype(float)
        b += 1
        k = min(res.t.size, int(np.isfinite(fy_w).sum()))
        fy_c = res.grf[:k, 1]
        peak = fy_c.max()
        pad = np.r_[fy_c[0], fy_c, fy_c[-1]]
        lo = np.minimum(np.minimum(pad[:-2], pad[1:-1]), pad[2:])
        hi = np.maximum(np.maximum(pad[:-2], pad[1:-1]), pad[2:])
        assert np.max(np.maximum(lo - fy_w[:k], fy_w[:k] - hi)) < 0.01 * peak
        for which, (pw, pc) in enumerate(zip(grf_peaks(res.t[:k], fy_w[:k], res.contact_time),
                                             grf_peaks(res.t[:k], fy_c, res.contact_time))):
            assert (pw.value is None) == (pc.value is None)
            if pc.value is None:
                continue
            if abs(pw.value - pc.value) > 0.01 * pc.value:
                spread = [pc.value] + [_perturbed_peak(jumper, onsets, which, seed) for seed in range(6)]
                assert 0.99 * min(spread) <= pw.value <= 1.01 * max(spread), (b, which, pw.value, spread)
                conditioned.append(b)
            else:
                assert abs(pw.time - pc.time) <= 2 * jumper.timestep
    assert len(conditioned) <= 2, conditioned


def _perturbed_peak(jumper, onsets, which, seed):
    """The passive (0) or active (1) GRF peak of a CPU run whose touch-down velocities and activations are scaled by
    1 + 1e-5 N(0, 1) each (seeded): how well the reference itself is conditioned."""
    rng = np.random.default_rng(seed)
    run = LongJumpRun(jumper, onsets)
    run.reset()
    run.data.qvel[:] *= 1 + 1e-5 * rng.standard_normal(run.model.nv)
    run.data.act[:] *= 1 + 1e-5 * rng.standard_normal(run.model.na)
    res = run.run()
    return grf_peaks(res.t, res.grf[:, 1], res.contact_time)[which].value


@pytest.mark.slow
def test_one_world_per_onset_set_bit_identical_run_to_run(batch, monkeypatch):
    """Three of the sets alone, in another order: each world's take-off sample, GRF and outcome are the bits it had in
    the batch of 102 (no world sees another; Warp's CPU device is deterministic).  And the captured graph's replays
    are the bits of launching every kernel, which a device that cannot capture falls back to with a warning (checked
    over the first 30 ms: launches cost 24-41 ms per step here)."""
    jumper, rows, wb, r = batch
    pick = [5, 0, 17]
    alone = wb.rollout(rows[pick], grf=True)
    for k, b in enumerate(pick):
        assert alone.step[k] == r.step[b]
        assert np.array_equal(alone.grf[k], r.grf[b], equal_nan=True)
        assert alone.outcomes[k] == r.outcomes[b]
    short = warp_batch.WarpBatch(LongJumper(t_max=0.03), device="cpu")
    replayed = short.rollout(rows[pick[:2]], grf=True)

    class NoCapture:
        def __enter__(self):
            raise RuntimeError("no memory pool")

        def __exit__(self, *exc):
            return False
    monkeypatch.setattr(wp, "ScopedCapture", NoCapture)
    with pytest.warns(RuntimeWarning, match=r"cannot capture the step on this device \(no memory pool\)"):
        launched = short.rollout(rows[pick[:2]], grf=True)
    assert replayed.status == launched.status == [NO_TAKEOFF, NO_TAKEOFF]
    assert np.isfinite(replayed.grf[:, :150]).all()
    assert np.array_equal(replayed.grf, launched.grf, equal_nan=True)


@pytest.mark.slow
def test_the_callbacks_belong_to_the_warp_model_alone():
    """Another MuJoCo Warp model (MuJoCo's own muscle) steps bit for bit as if leglab's were not there while leglab's
    model steps between its steps; its callbacks stay empty, and no CPU MuJoCo callback is installed."""
    import mujoco_warp as mjw
    xml = """<mujoco><worldbody><body><joint name="j" type="slide"/><geom size="0.1" mass="1"/></body></worldbody>
      <actuator><muscle joint="j" lengthrange="-1 1"/></actuator></mujoco>"""
    other = mujoco.MjModel.from_xml_string(xml)
    wb = warp_batch.WarpBatch(device="cpu")
    run = wb.run()
    run.set_onsets(stored_optimum())
    run.reset()

    def stepped(between):
        with wp.ScopedDevice("cpu"):
            m = mjw.put_model(other)
            d = mjw.put_data(other, mujoco.MjData(other), nworld=2)
            d.ctrl.fill_(0.7)
            for k in range(20):
                mjw.step(m, d)
                if k == 9:
                    between()
            assert m.callback.act_dyn is None and m.callback.act_bias is None and m.callback.passive is None
            return d.qpos.numpy().copy(), d.act.numpy().copy(), d.actuator_force.numpy().copy()

    def leglab_steps():
        mw, _ = wb._warp_model()
        dw = mjw.put_data(run.model, run.data, nworld=1, njmax=8)
        for _ in range(3):
            mjw.step(mw, dw)
        act = dw.act.numpy()[0]
        assert np.all(np.isfinite(act)) and np.all(act[1::2][:6] != run.data.act[1::2][:6].astype(np.float32))  # l_CE moved
    alone = stepped(lambda: None)
    beside = stepped(leglab_steps)
    assert all(np.array_equal(a, b) for a, b in zip(alone, beside))
    assert not engine.installed()


@pytest.mark.slow
def test_a_diverging_world_is_the_diverged_status_beside_a_jump():
    """A jumper whose ball law diverges (v_unit 1e-4 at a 0.9 ms step) diverges on Warp too: the DIVERGED status for
    every world, found by the take-off kernel's check of the state (non-finite, or l_CE outside (0, k) l_opt)."""
    from conftest import LEGLAB_0_2_OPTIMUM
    x = np.array([LEGLAB_0_2_OPTIMUM[k] for k in MUSCLES])
    with pytest.warns(RuntimeWarning):
        jumper = LongJumper(ball_law={"v_unit": 1e-4}, timestep=9e-4, heel={"mode": "pad"},
                            touchdown=params.TOUCHDOWN_LEGLAB_0_2)
    r = warp_batch.WarpBatch(jumper, device="cpu").rollout(np.array([x, x]))
    assert [o.status for o in r.outcomes] == [DIVERGED, DIVERGED]
    assert [o.status for o in MujocoBatch(jumper).outcomes(np.array([x, x]), 2)] == [DIVERGED, DIVERGED]


@pytest.mark.slow
def test_leglab_optimize_on_warp_keeps_the_stored_optimum(tmp_path, capsys):
    """``leglab optimize --engine warp --device cpu``: Nelder-Mead from the stored optimum (a polished optimum: every
    vertex of fmins' simplex jumps shorter) returns it, with the Warp distance within 1 mm of MuJoCo's and the
    reported distance MuJoCo's own (the optimum re-simulated there)."""
    import json

    from leglab import cli
    from leglab.jumpers.longjump import save_onsets
    start = tmp_path / "start.json"
    save_onsets(start, stored_optimum())
    out = tmp_path / "onsets.json"
    assert cli.main(["optimize", "--engine", "warp", "--device", "cpu", "--method", "nelder-mead", "--start",
                     str(start), "--max-evaluations", "3", "--out", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    reference = MujocoBatch().outcomes(np.array([[stored_optimum()[m] for m in MUSCLES]]), 1)[0].distance
    assert rep["onsets"] == stored_optimum() and rep["n_evaluations"] == 3 and rep["engine"] == "warp"
    assert rep["distance_m"] == reference
    assert abs(rep["distances_m"]["warp"] - reference) < 1e-3
    assert json.loads(out.read_text())["engine"] == "warp"


@pytest.mark.slow
def test_a_population_near_the_optimum_ranks_on_warp_as_on_mujoco():
    """Twelve onset sets near the stored optimum, what a converging search sees (preactivations up to 5 % below
    their feasible limits, where the optimum sits, and GAS's switch within 5 ms): the search's objective on Warp ranks
    them as on MuJoCo, each value within 1 mm."""
    from leglab.optimization import longjump as longjump_opt
    rng = np.random.default_rng(4)
    x0 = np.array([stored_optimum()[m] for m in MUSCLES])
    pre = x0 < 0
    xs = [np.where(pre, x0 * (1 - rng.uniform(0, 0.05, 6)), np.maximum(x0 + rng.uniform(-0.005, 0.005, 6), 0.0))
          for _ in range(12)]
    on_warp = np.array(longjump_opt.DistanceObjective(engine=warp_batch.WarpBatch(device="cpu")).batch(xs))
    on_mujoco = np.array(longjump_opt.DistanceObjective(engine="mujoco").batch(xs))
    assert np.all(on_mujoco > 4.0)
    assert np.array_equal(np.argsort(on_warp), np.argsort(on_mujoco)) and np.max(np.abs(on_warp - on_mujoco)) < 1e-3


# ---- the batched task ----------------------------------------------------------------------------------------
def _episode(env_step, actions):
    """Step until the episode ends: (observations per step, the rewards, the step it ended, terminated)."""
    series, rewards = [], []
    for k, a in enumerate(actions):
        obs, reward, terminated, truncated, _ = env_step(a)
        series.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            return series, rewards, k, bool(terminated)
    raise AssertionError("the episode did not end")


def _task_actions(domain, n_max):
    """(the single task's options, its reference stimulation per 1 ms control step): the long jump's stored optimum
    (preactivation as the task option, GAS switching on), the squat jump's VSB reference (STIM0, then 1 from each
    onset)."""
    if domain == "longjump":
        opt = stored_optimum()
        stim = [[1.0 if opt[m] < 0 else float(0.001 * (k + 1) > opt[m]) for m in MUSCLES] for k in range(n_max)]
        return {"preactivation": {m: -o for m, o in opt.items() if o < 0}}, np.array(stim)
    from leglab.jumpers import squatjump as sj
    jumper, onsets = sj.reference("casius2013")
    stim = [[1.0 if 0.001 * (k + 1) > onsets[m] else jumper.stim0[m] for m in MUSCLES] for k in range(n_max)]
    return {"reference": "casius2013"}, np.array(stim)


@pytest.mark.slow
@pytest.mark.parametrize("domain, gym_id, cls, least", [
    ("longjump", "leglab/LongJump-v0", "LongJumpVectorEnv", 1.0),
    ("squatjump", "leglab/SquatJump-v0", "SquatJumpVectorEnv", 0.1)])
def test_the_vector_task_steps_each_world_as_the_single_task(domain, gym_id, cls, least):
    """Three worlds in one call: world 0 with the task's reference stimulation, world 1 with random stimulations,
    world 2 with constant 0.5 (no partner).  Worlds 0 and 1 against the single task (``leglab/LongJump-v0``,
    ``leglab/SquatJump-v0``) on the CPU with the same actions: the same spaces, every observation element within 1e-3
    of its largest value over the episode (measured 5e-4 in the long jump, joint velocities), the reward within 1 mm,
    termination at the same step; the ended worlds restart on the next step (Gymnasium's next-step autoreset) with
    the reset observation and reward 0."""
    import gymnasium

    import leglab.tasks.gym  # noqa: F401  (registers the ids)
    from leglab.tasks import warp_vector
    rng = np.random.default_rng(8)
    n_max = 600
    options, stim = _task_actions(domain, n_max)
    rand = np.clip(stim + rng.uniform(-0.4, 0.2, stim.shape), 0.0, 1.0)
    vec = getattr(warp_vector, cls)(3, device="cpu", **options)
    single = gymnasium.make(gym_id, task_kwargs=options)
    assert vec.single_action_space == single.action_space
    assert vec.single_observation_space == single.observation_space
    reset_obs, _ = vec.reset()
    assert vec.observation_space.contains({k: v for k, v in reset_obs.items()})
    rows, ends = [], {}
    for k in range(n_max):
        rows.append(vec.step(np.stack([stim[k], rand[k], np.full(6, 0.5)])))
        for w in np.flatnonzero(rows[-1][2] | rows[-1][3]):
            ends.setdefault(int(w), k)
        if len(rows) > 2 + max(ends.get(0, n_max), ends.get(1, n_max)):
            break
    for w, actions in ((0, stim), (1, rand)):
        single.reset()
        series, rewards, end, terminated = _episode(single.step, actions)
        assert terminated and ends[w] == end and rows[end][2][w]
        assert abs(rows[end][1][w] - rewards[end]) < 1e-3 and rewards[end] > least
        assert all(rows[k][1][w] == 0.0 for k in range(end))
        for key in series[0]:
            ref = np.array([s[key] for s in series])
            got = np.array([rows[k][0][key][w] for k in range(end + 1)])
            scale = np.maximum(np.abs(ref).max(axis=0), 1e-9)
            assert np.max(np.abs(got - ref) / scale) < 1e-3, (w, key, np.max(np.abs(got - ref) / scale))
        obs, reward, terminated, truncated, _ = rows[end + 1]   # the next step restarts the world
        assert reward[w] == 0.0 and not terminated[w] and not truncated[w]
        assert all(np.array_equal(obs[key][w], reset_obs[key][w]) for key in obs)
    vec.close()


@pytest.mark.slow
def test_make_vec_gives_warp_worlds_that_truncate_as_the_single_task():
    """``gymnasium.make_vec("leglab/LongJump-v0", 2, device="cpu")`` is the Warp vector environment; with a 20 ms time
    limit both worlds are truncated at step 20, as the single task is, and restart on the next step."""
    import gymnasium

    import leglab.tasks.gym  # noqa: F401
    from leglab.tasks.warp_vector import LongJumpVectorEnv
    vec = gymnasium.make_vec("leglab/LongJump-v0", num_envs=2, device="cpu", task_kwargs={"time_limit": 0.02})
    single = gymnasium.make("leglab/LongJump-v0", task_kwargs={"time_limit": 0.02})
    assert isinstance(vec.unwrapped, LongJumpVectorEnv) and vec.num_envs == 2
    vec.reset()
    single.reset()
    a = np.full(6, 0.3)
    for _ in range(20):
        _, r, te, tr, _ = vec.step(np.stack([a, a]))
        _, r1, te1, tr1, _ = single.step(a)
        assert list(tr) == [tr1, tr1] and not te.any() and not te1 and list(r) == [0.0, 0.0]
    assert tr1 and tr.all()
    _, r, te, tr, _ = vec.step(np.stack([a, a]))
    assert not tr.any() and not te.any()
    with pytest.raises(ValueError, match=r"squatjump/max_jump has no MuJoCo Warp vector environment"):
        from leglab.tasks.warp_vector import make_vector_env
        make_vector_env(1, "squatjump", "max_jump")
    vec.close()


@pytest.mark.slow
def test_the_wobbling_jumper_and_the_heel_pad_jump_as_in_cpu_mujoco():
    """The kernels of the other layouts' laws: the jumper with wobbling masses (the soft-tissue couplings, ch. II
    Eqs. 6, 9) at its stored optimum, and the heel pad instead of the fixation: within 1 mm of CPU MuJoCo."""
    for jumper in (LongJumper(wobbling=True), LongJumper(heel={"mode": "pad"})):
        rows = np.array([[stored_optimum(jumper.wobbling)[m] for m in MUSCLES]])
        warp_out = warp_batch.WarpBatch(jumper, device="cpu").outcomes(rows)[0]
        cpu = MujocoBatch(jumper).outcomes(rows, 1)[0]
        assert warp_out.status == cpu.status == TOOK_OFF
        assert abs(warp_out.distance - cpu.distance) < 1e-3, (jumper, warp_out, cpu)
        assert abs(warp_out.contact_time - cpu.contact_time) < jumper.timestep
