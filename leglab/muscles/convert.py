"""MuJoCo ``<muscle>`` actuators replaced by leglab's compliant-tendon MTC (VSB §5-§6), by a documented rule.

MuJoCo's muscle (its documentation, "Muscles"; the compiled ``actuator_gainprm``) has a rigid tendon: the actuator
length L = tendon length splits into a constant tendon part LT and the fibre, L = LT + L0 * l_rel, with
L0 = (lengthrange[1] - lengthrange[0]) / (range[1] - range[0]) and LT = lengthrange[0] - range[0] * L0, and the
peak active force F0 (``force``, or ``scale / acc0`` when ``force`` < 0; the compiled gainprm[2] holds it).

leglab's rule (docs/provenance.md, "Converted MuJoCo muscles"): F_MAX = F0, l_CE,OPT = L0 and the SE's slack length
L_SE,0 = LT, so that at zero force a converted muscle has MuJoCo's fibre length; the SE stretches by ``se_strain``
(VSB and thesis: 4 %) of L_SE,0 at F_MAX, which shortens the fibre under load where MuJoCo's tendon does not.  The
shape constants (force-length width, force-velocity, PE, Hatze activation) are the VSB variant's; MuJoCo's own
``lmin``, ``lmax``, ``vmax``, ``fpmax``, ``fvmax`` are not used (the VSB law replaces them).  The MTC length is the
tendon's length (any tendon: fixed or spatial); its moment arms are MuJoCo's tendon Jacobian.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from types import MappingProxyType

import mujoco
import numpy as np

from leglab.physics import fibres, params
from leglab.physics import muscle as mus
from leglab.sim import passive
from leglab.sim.engine import structure, write_layout
from leglab.sim.hold import compile_guard
from leglab.util.validate import ArgumentError, choice, number

LAYOUT = "leglab_layout"
#: the VSB variant whose shape constants a converted muscle takes by default (the thesis's MTCs, ch. V)
DEFAULT_VARIANT = "casius2013"


@dataclass(frozen=True)
class Conversion:
    """A converted model and what the rule derived: ``parameters`` {muscle: (F_MAX N, l_CE,OPT m, L_SE,0 m)}."""

    model: mujoco.MjModel
    parameters: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    se_strain: float = 0.04
    variant: str = DEFAULT_VARIANT
    spec: mujoco.MjSpec | None = None   # the converted MJCF (``spec.to_xml()`` writes it)


def _spec(source) -> mujoco.MjSpec:
    if isinstance(source, mujoco.MjSpec):
        return source.copy()
    if isinstance(source, (str, os.PathLike)) and not str(source).lstrip().startswith("<"):
        path = os.fspath(source)
        if not os.path.isfile(path):
            raise ArgumentError(f"model = {path!r} is not an MJCF file")
        return mujoco.MjSpec.from_file(path)
    if isinstance(source, str):
        return mujoco.MjSpec.from_string(source)
    raise ArgumentError(f"model = {source!r} is not an MJCF path, an MJCF string or an MjSpec")


def _is_muscle(m: mujoco.MjModel, i: int) -> bool:
    """A MuJoCo muscle: ``<muscle>`` or a ``<general>`` with muscle gain (MyoSuite's legs)."""
    return m.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_MUSCLE


def muscle_actuators(source) -> list:
    """Names of the MuJoCo muscle actuators of an MJCF (path, string or MjSpec), in actuator order."""
    with compile_guard():
        m = _spec(source).compile()
    return [m.actuator(i).name for i in range(m.nu) if _is_muscle(m, i)]


def derived(m: mujoco.MjModel, i: int) -> tuple:
    """(F0 N, L0 m, LT m) of MuJoCo muscle actuator ``i`` of a compiled model, from MuJoCo's definitions."""
    r0, r1, f0 = m.actuator_gainprm[i, 0], m.actuator_gainprm[i, 1], m.actuator_gainprm[i, 2]
    lr0, lr1 = m.actuator_lengthrange[i]
    if f0 <= 0.0:   # not yet resolved by the compiler: force = scale / acc0
        f0 = m.actuator_gainprm[i, 3] / m.actuator_acc0[i]
    l0 = (lr1 - lr0) / (r1 - r0)
    return float(f0), float(l0), float(lr0 - r0 * l0)


TENDONS = ("compliant", "rigid")


def compliant(source, *, muscles=None, se_strain: float = 0.04, variant: str = DEFAULT_VARIANT,
              overrides: dict | None = None, timestep: float | None = None, tendon: str = "compliant") -> Conversion:
    """Compile an MJCF with its MuJoCo muscles replaced by leglab's compliant-tendon MTCs (module docstring: the rule).

    Args:
        source: an MJCF file, an MJCF string or an MjSpec (not changed).
        muscles: names of the muscle actuators to convert (default all); the others stay MuJoCo's.
        se_strain: SE strain at F_MAX, in (0, 0.2] (VSB §5A: 0.04).
        variant: the VSB constants (``params.VARIANTS``).
        overrides: {muscle: {"f_max": N, "l_opt": m, "l_se0": m}} replacing the derived values (e.g. OpenSim's
            optimal fibre and tendon slack lengths).
        timestep: the converted model's step (s), (0, 0.01]; None keeps the MJCF's.  A compliant SE makes the
            fibre's ODE stiff where the tendon is short: MyoSuite's legs (glmin1's 1.6 cm SE) diverge at their
            2 ms and run at 0.5 ms (Euler) or 1 ms (RK4); the divergence stops with a message naming the fibre.
        tendon: ``"compliant"`` (the SE) or ``"rigid"`` (for comparison: l_CE = l_MTC - L_SE,0, v_CE = v_MTC, the
            VSB CE and PE laws without an SE; marked by an SE strain of 0 in the parameter vector).

    Returns:
        The :class:`Conversion`; step its model inside :func:`leglab.sim.engine.hill_callbacks` after :func:`rest`.
    """
    se_strain = number("se_strain", se_strain, 0.0, 0.2, lo_open=True)
    choice("tendon", tendon, TENDONS)
    if timestep is not None:
        timestep = number("timestep", timestep, 0.0, 0.01, lo_open=True)
    choice("variant", variant, params.VARIANTS)
    spec = _spec(source)
    with compile_guard():
        original = spec.compile()
    found = [original.actuator(i).name for i in range(original.nu) if _is_muscle(original, i)]
    chosen = found if muscles is None else list(muscles)
    for name in chosen:
        if name not in found:
            raise ArgumentError(f"muscles: {name!r} is not a MuJoCo muscle actuator of the model; its muscles are "
                                f"{found}")
    table = _table(original, chosen, dict(overrides or {}))
    const = replace(params.VARIANTS[variant], se_strain=se_strain if tendon == "compliant" else 0.0)
    _edit(spec, {name: mus.parameter_vector(*values, const) for name, values in table.items()}, original.nu)
    if timestep is not None:
        spec.option.timestep = timestep
    model = load(spec)
    return Conversion(model, MappingProxyType(table), const.se_strain, variant, spec)


def write(conversion: Conversion, path) -> str:
    """Write the converted MJCF to ``path`` (atomically), with its mesh and texture folders made absolute so that the
    file loads from anywhere (:func:`load`).  Returns the path as text."""
    from leglab.util.io import write_text
    spec = conversion.spec.copy()
    base = spec.modelfiledir or os.getcwd()
    for key in ("meshdir", "texturedir"):
        folder = getattr(spec, key)
        if folder:
            setattr(spec, key, os.path.abspath(os.path.join(base, folder)))
    write_text(path, spec.to_xml())
    return str(path)


def load(source) -> mujoco.MjModel:
    """Compile a converted MJCF (path, string or MjSpec, e.g. one written by ``leglab convert``) and write the
    callbacks' ``leglab_layout`` (it is derived from the compiled model, so files carry none)."""
    spec = _spec(source)
    with compile_guard():
        model = spec.compile()
    write_layout(model)
    return model


def _table(original: mujoco.MjModel, chosen: list, overrides: dict) -> dict:
    """{muscle: (F_MAX, l_CE,OPT, L_SE,0)} by the rule (module docstring), with the overrides; ArgumentError naming
    the muscle and the value where one is unusable."""
    for name, values in overrides.items():
        if name not in chosen:
            raise ArgumentError(f"overrides: {name!r} is not a converted muscle ({chosen})")
        unknown = set(values) - {"f_max", "l_opt", "l_se0"}
        if unknown:
            raise ArgumentError(f"overrides[{name!r}]: {sorted(unknown)} unknown; expected f_max, l_opt, l_se0")
    table = {}
    for name in chosen:
        i = original.actuator(name).id
        if original.actuator_trntype[i] != mujoco.mjtTrn.mjTRN_TENDON or original.actuator_gear[i, 0] != 1.0:
            raise ArgumentError(f"muscle {name!r} must act on a tendon with gear 1 (leglab's MTC length is the "
                                "tendon's length)")
        o = overrides.get(name, {})
        f0, l0, lt = derived(original, i)
        table[name] = (float(o.get("f_max", f0)), float(o.get("l_opt", l0)), float(o.get("l_se0", lt)))
        for key, value in zip(("f_max", "l_opt", "l_se0"), table[name]):
            if not np.isfinite(value) or value <= 0.0:
                raise ArgumentError(f"muscle {name!r}: {key} = {value!r} (from MuJoCo's lengthrange and range, or "
                                    "the override) must be finite and > 0")
    return table


def _edit(spec: mujoco.MjSpec, vectors: dict, nu: int) -> None:
    """Turn the actuators named in ``vectors`` into user-dynamics MTCs (act = [gamma, l_CE], force from the bias
    callback, ``user`` = the VSB parameter vector) and put the ``leglab_layout`` numeric first (the callbacks find it
    at numeric 0)."""
    spec.nuser_actuator = max(spec.nuser_actuator, mus.N_PARAMS)
    for act in spec.actuators:
        if act.name in vectors:
            act.userdata = vectors[act.name]
            act.dyntype = mujoco.mjtDyn.mjDYN_USER
            act.actdim = 2
            act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
            act.gainprm = np.zeros_like(act.gainprm)
            act.biastype = mujoco.mjtBias.mjBIAS_USER
            act.biasprm = np.zeros_like(act.biasprm)
            act.dynprm = np.zeros_like(act.dynprm)
            act.actlimited = mujoco.mjtLimited.mjLIMITED_FALSE
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [0.0, 1.0]
    others = [(n.name, list(n.data), n.size) for n in spec.numerics]
    for n in list(spec.numerics):
        spec.delete(n)
    lay = spec.add_numeric()
    lay.name = LAYOUT
    lay.size = passive.layout_size(nu)
    for name, data, size in others:
        n = spec.add_numeric()
        n.name, n.data, n.size = name, data, size


def rest(model: mujoco.MjModel, data: mujoco.MjData, stim: float = 0.0) -> None:
    """Give every converted MTC its resting fibre state at the current posture: gamma = 0 (not activated) and the
    l_CE at which SE, PE and CE forces balance at the minimal active state q0 (VSB §6; the isometric balance of
    :mod:`leglab.physics.fibres`; a rigid tendon's fibre is l_MTC - L_SE,0).  ``stim`` is written to the MTCs'
    controls."""
    stim = number("stim", stim, 0.0, 1.0)
    mujoco.mj_fwdPosition(model, data)
    ids = structure(model).mtc_ids.tolist()   # the engine's own list of leglab MTCs
    if not ids:
        return
    P = np.array([model.actuator_user[i] for i in ids])
    l_mtc = np.array([data.actuator_length[i] + model.actuator_user[i, mus.P_LMTC0] for i in ids])
    rigid = P[:, mus.P_SE_STRAIN] == 0.0
    out = np.zeros((len(ids), 4))
    if np.any(~rigid):
        out[~rigid] = fibres.touchdown_fibres(P[~rigid], l_mtc[~rigid], np.zeros(int(np.sum(~rigid))),
                                              np.ones(int(np.sum(~rigid))), False,
                                              [model.actuator(i).name for i, r in zip(ids, rigid) if not r])
    out[rigid, 2] = l_mtc[rigid] - P[rigid, mus.P_LSE0]   # a rigid tendon: the fibre is the rest of the MTC
    for i, (_, gamma, l_ce, _) in zip(ids, out):
        adr = model.actuator_actadr[i]
        data.act[adr], data.act[adr + 1] = gamma, l_ce
        data.ctrl[i] = stim
