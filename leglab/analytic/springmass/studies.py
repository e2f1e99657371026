"""Thesis ch. II: the spring-mass models' parameter studies -- the angle of attack x stiffness sweep (Fig. 5) and the
least-squares fit of the two-mass model to a measured GRF (ch. II Numerical methods), with the force-file reader."""
from __future__ import annotations

import math
import os
from dataclasses import asdict

import numpy as np

from leglab.analytic.springmass.model import REF, TwoMass, check_inputs, simulate
from leglab.results import FitResult, SweepResult
from leglab.util.parallel import executor_context, imap, pmap
from leglab.util.progress import bar as progress_bar
from leglab.util.validate import ArgumentError


def _sweep_point(args):
    model, k, alpha, fixed = args
    r = simulate(model, k=k, alpha0_deg=alpha, **fixed)  # sweep checked the grid: nothing to catch here
    if r.distance is None:
        return (math.nan, r.max_leg_shortening, math.nan)
    active = r.active_peak if model == "twomass" else r.peak_force
    return (r.distance, r.max_leg_shortening, math.nan if active is None else active)


def sweep(model: str = "simple", *, alpha0_deg: np.ndarray = np.linspace(45, 80, 36),
          k: np.ndarray = np.linspace(5e3, 40e3, 36), executor: object = "process", max_workers: int | None = None,
          progress: bool = False, **fixed: object) -> SweepResult:
    """Jump distance, maximal leg shortening and maximal active force over a grid of angle of attack x leg
    stiffness (Fig. 5 A-I).

    Args:
        model: ``"simple"``, ``"lengthening"`` or ``"twomass"``.
        alpha0_deg: angles of attack (deg).
        k: leg stiffnesses (N/m).
        executor: where the grid points run (:mod:`leglab.util.parallel`; default a process pool).
        max_workers: pool size (default one per core).
        progress: show a progress bar.
        **fixed: further keyword arguments of :func:`simulate` (v0, mass, ...).

    Returns:
        A :class:`~leglab.results.SweepResult`.
    """
    alpha0_deg, k = np.asarray(alpha0_deg, float).ravel(), np.asarray(k, float).ravel()
    if alpha0_deg.size == 0 or k.size == 0:
        raise ArgumentError(f"sweep: alpha0_deg ({alpha0_deg.size} values) and k ({k.size}) need a value each at least")
    for kk in (k.min(), k.max()):  # every grid point lies in the box of the corners: checked before any work
        for a in (alpha0_deg.min(), alpha0_deg.max()):
            check_inputs(model, k=float(kk), alpha0_deg=float(a), **fixed)
    jobs = [(model, float(kk), float(a), fixed) for kk in k for a in alpha0_deg]
    with executor_context(executor, max_workers) as ex:
        it = imap(_sweep_point, jobs, ex, chunksize=max(1, len(jobs) // 64))
        if progress:
            it = progress_bar(it, total=len(jobs), desc=f"sweep {model}", unit="sim")
        vals = np.array(list(it)).reshape(k.size, alpha0_deg.size, 3)
    dist = vals[..., 0]
    i, j = np.unravel_index(np.nanargmax(dist), dist.shape)
    best_per_k = np.nanmax(dist, axis=1)
    ok = best_per_k >= 0.99 * dist[i, j]
    return SweepResult(model=model, alpha0_deg=alpha0_deg, k=k, distance=dist, max_leg_shortening=vals[..., 1],
                       max_active_force=vals[..., 2], optimum=dict(k=float(k[i]), alpha0_deg=float(alpha0_deg[j]),
                                                                   distance=float(dist[i, j])),
                       minimal_stiffness=float(k[np.argmax(ok)]),
                       best_alpha_per_k=alpha0_deg[np.nanargmax(dist, axis=1)])


def best_angle(model: str, k: float, *, lo: float = 2.5, hi: float = 88.0, step: float = 2.5, xtol: float = 0.05,
               **fixed: object) -> tuple:
    """(angle of attack in deg, distance in m) of the longest jump at stiffness ``k`` (N/m): a grid of ``step``
    over [lo, hi], then a bounded golden-section search around its best point to ``xtol`` (deg).  (None, None)
    without a take-off.  Raises ArgumentError when the best angle lies on ``lo`` or ``hi`` (the search did not
    contain its optimum)."""
    from scipy.optimize import minimize_scalar

    def dist(a):
        d = simulate(model, k=k, alpha0_deg=float(a), **fixed).distance
        return -np.inf if d is None else d
    grid = np.arange(lo, hi + 1e-9, step)
    vals = np.array([dist(a) for a in grid])
    if not np.isfinite(vals).any():
        return None, None
    j = int(np.argmax(vals))
    if j in (0, grid.size - 1):
        raise ArgumentError(f"best_angle: the best angle of attack at k = {k:g} N/m lies on the search's bound "
                            f"{grid[j]:g}° (searched {lo:g}–{hi:g}°); widen lo/hi")
    res = minimize_scalar(lambda a: -dist(a), bounds=(grid[j - 1], grid[j + 1]), method="bounded",
                          options={"xatol": xtol})
    a, d = (float(res.x), float(-res.fun)) if -res.fun >= vals[j] else (float(grid[j]), float(vals[j]))
    return a, d


def stiffness_scan(model: str, k, **kw: object) -> tuple:
    """(k, best angle (deg), best distance (m)) arrays over the stiffnesses ``k`` (N/m), each by :func:`best_angle`
    (``kw``: its options and :func:`simulate`'s).  With k up to a rigid leg it contains the optimum over stiffness
    wherever that lies (the grids of Fig. 5 stop at 40 kN/m)."""
    k = np.asarray(k, float).ravel()
    best = [best_angle(model, float(kk), **kw) for kk in k]
    return (k, np.array([np.nan if a is None else a for a, _ in best]),
            np.array([np.nan if d is None else d for _, d in best]))


FIT_PARAMETERS = ("k", "eps", "mu", "lam", "log10_d", "v2", "alpha_v2_deg")


class _FitResidual:
    """Picklable residual of :func:`fit` (so the Jacobian columns can run on an executor)."""

    def __init__(self, t, fx, fy, start, names, scale, kw, rtol):
        self.t, self.fx, self.fy, self.start, self.names, self.scale, self.kw, self.rtol = \
            t, fx, fy, start, names, scale, kw, rtol

    def params(self, x):
        p = dict(self.start)
        p.update({n: float(v * s) for n, v, s in zip(self.names, x, self.scale)})
        return p

    def __call__(self, x):
        p = self.params(x)
        tm = TwoMass(mu=p["mu"], lam=p["lam"], log10_d=p["log10_d"], c_over_d=p["c_over_d"], nu=p["nu"], v2=p["v2"],
                     alpha_v2_deg=p["alpha_v2_deg"])
        try:
            r = simulate("twomass", k=p["k"], eps=p["eps"], twomass=tm, rtol=self.rtol, atol=1e-9, n_samples=400,
                         **self.kw)
        except ArgumentError:
            raise  # the fit's bounds lie inside the model's ranges: a bad argument is a bug, never a residual
        except (ValueError, RuntimeError):
            return np.full(2 * self.t.size, 1e4)
        mx = np.interp(self.t, r.t, r.grf[:, 0], right=0.0)
        my = np.interp(self.t, r.t, r.grf[:, 1], right=0.0)
        return np.concatenate([mx - self.fx, my - self.fy])


def fit(t: np.ndarray, fx: np.ndarray, fy: np.ndarray, *, mass: float, v0: float, alpha0_deg: float,
        v0y: float = 0.0, leg_length: float = REF["leg_length"], initial: dict | None = None,
        fit_parameters: tuple = FIT_PARAMETERS, max_nfev: int = 200, rtol: float = 1e-7,
        executor: object = "process", max_workers: int | None = None) -> FitResult:
    """Least-squares fit of the two-mass model's GRF to a measured (t, Fx, Fy) (ch. II Numerical methods).

    Args:
        t, fx, fy: the measured force (s, N, N), 1-D, at least 10 finite samples, t strictly increasing.
        mass: body mass (kg), given.
        v0: horizontal touch-down velocity (m/s), given.
        alpha0_deg: angle of attack (deg), given.
        v0y: vertical touch-down velocity (m/s), given.
        leg_length: leg length (m), given.
        initial: start values of the fitted parameters; None for Tab. 1.
        fit_parameters: which of k, eps, mu, lam, log10_d, v2, alpha_v2_deg to fit (default all).
        max_nfev: residual evaluations allowed.
        rtol: integrator tolerance of each model run.
        executor: where the finite-difference Jacobian columns run (:mod:`leglab.util.parallel`).
        max_workers: pool size.

    Returns:
        A :class:`~leglab.results.FitResult`: the fitted values, the RMS residual (N), whether it converged and
        the optimiser's message.
    """
    from scipy.optimize import least_squares
    t, fx, fy = (np.asarray(a, float) for a in (t, fx, fy))
    if not (t.ndim == fx.ndim == fy.ndim == 1 and t.size == fx.size == fy.size):
        raise ValueError(f"t, fx, fy must be 1-D with equal lengths (got {t.shape}, {fx.shape}, {fy.shape})")
    if t.size < 10 or not np.all(np.isfinite(np.concatenate([t, fx, fy]))) or np.any(np.diff(t) <= 0):
        raise ValueError("t, fx, fy need at least 10 finite samples with strictly increasing t")
    unknown = sorted(set(fit_parameters) - set(FIT_PARAMETERS))
    if unknown:
        raise ValueError(f"fit_parameters {unknown} unknown; allowed {list(FIT_PARAMETERS)}")
    check_inputs("twomass", mass=mass, v0=v0, alpha0_deg=alpha0_deg, v0y=v0y, leg_length=leg_length)  # the givens
    start = {"k": REF["k"], "eps": REF["eps"], **asdict(TwoMass()), **(initial or {})}
    bounds = {"k": (2e3, 1e5), "eps": (-5e-3, 1.5e-2), "mu": (0.02, 1.0), "lam": (0.05, 0.8), "log10_d": (5.0, 9.5),
              "v2": (0.0, 15.0), "alpha_v2_deg": (-30.0, 80.0)}
    names = list(fit_parameters)
    scale = np.array([max(abs(start[n]), 1e-3) for n in names])

    residual = _FitResidual(t, fx, fy, start, names, scale,
                            dict(alpha0_deg=alpha0_deg, v0=v0, v0y=v0y, mass=mass, leg_length=leg_length), rtol)
    unpack = residual.params

    lo = np.array([bounds[n][0] for n in names]) / scale
    hi = np.array([bounds[n][1] for n in names]) / scale
    x0 = np.clip(np.array([start[n] for n in names]) / scale, lo, hi)
    with executor_context(executor, max_workers) as ex:
        def jac(x, f0=None):
            h = 1e-4 * np.maximum(np.abs(x), 1.0)
            cols = pmap(residual, [x + hh * e for hh, e in zip(h, np.eye(x.size))], ex)
            f0 = residual(x) if f0 is None else f0
            return np.column_stack([(c - f0) / hh for c, hh in zip(cols, h)])
        res = least_squares(residual, x0, bounds=(lo, hi), max_nfev=max_nfev, x_scale="jac",
                            jac=lambda x: jac(x))
    fitted = {n: unpack(res.x)[n] for n in names}
    rms = float(np.sqrt(np.mean(res.fun ** 2)))
    return FitResult(parameters=fitted, rms_residual_N=rms, converged=bool(res.success), message=str(res.message),
                     n_evaluations=int(res.nfev))


def read_force_csv(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a measured GRF from a CSV file with a header naming the columns t, Fx, Fy (any case; extra columns
    ignored).

    Args:
        path: the CSV file.

    Returns:
        (t in s, Fx in N, Fy in N).
    """
    import csv

    from leglab.util.io import read_text
    rows = list(csv.reader(read_text(path, "force CSV").splitlines()))   # UTF-8, or an error naming the file
    if not rows:
        raise ValueError(f"{path}: empty file")
    header = [h.strip().lower() for h in rows[0]]
    need = ["t", "fx", "fy"]
    missing = [c for c in need if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; the header must name t, Fx, Fy (got {rows[0]})")
    idx = [header.index(c) for c in need]
    data = []
    for n, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) < len(header):
            raise ValueError(f"{path}: line {n} has {len(row)} values; expected {len(header)}")
        try:
            values = [float(row[i]) for i in idx]
        except ValueError:
            raise ValueError(f"{path}: line {n} has a non-numeric value: {row}") from None
        bad = [need[k] for k, v in enumerate(values) if not math.isfinite(v)]
        if bad:
            raise ValueError(f"{path}: line {n} has a non-finite {bad[0]} ({row[idx[need.index(bad[0])]]!r}); "
                             "every t, Fx, Fy must be a finite number")
        data.append(values)
    arr = np.array(data)
    if arr.shape[0] < 10:
        raise ValueError(f"{path}: {arr.shape[0]} data rows; at least 10 are needed")
    return arr[:, 0], arr[:, 1], arr[:, 2]
