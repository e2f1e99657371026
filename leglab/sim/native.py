"""Native leglab callbacks: numba ``cfunc``s handed to MuJoCo as C function pointers.

They run the same numba kernels as the Python callbacks (:mod:`leglab.physics.muscle`, :mod:`leglab.sim.passive`) but
without the Python trampoline and the GIL.  One compiled function serves every leglab model: the kernels
read all parameters from the model (``actuator_user``, ``numeric_data`` with the ``leglab_layout``).

The offsets of the few ``mjModel``/``mjData`` pointer fields they need are found at run time by
looking for the arrays' data pointers inside the structs of a probe model, so no MuJoCo header and no
compiler beyond numba's LLVM are needed.  The cfuncs are compiled on first use (a few seconds).
"""
from __future__ import annotations

import ctypes
import functools

import mujoco
import numpy as np
from llvmlite import ir
from numba import carray, cfunc, njit, types
from numba.extending import intrinsic

from leglab.sim import passive
from leglab.sim.hold import compile_guard

_MODEL_FIELDS = ("actuator_user", "numeric_data")
_DATA_FIELDS = ("act", "act_dot", "ctrl", "actuator_length", "actuator_velocity", "qpos", "qvel", "qfrc_passive")


@intrinsic
def _load_i64(typingctx, base, offset):
    """*(int64 *)((char *) base + offset)"""
    sig = types.int64(types.voidptr, types.int64)

    def codegen(context, builder, signature, args):
        addr = builder.add(builder.ptrtoint(args[0], ir.IntType(64)), args[1])
        return builder.load(builder.inttoptr(addr, ir.IntType(64).as_pointer()))
    return sig, codegen


@intrinsic
def _as_f64_ptr(typingctx, addr):
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], ir.DoubleType().as_pointer())
    return sig, codegen


@njit
def _f64(base, offset, n):
    """float64 array of length n at the pointer stored at byte ``offset`` of struct ``base``."""
    return carray(_as_f64_ptr(_load_i64(base, offset)), (n,))


@njit
def _mtc_row(lay, i):
    """Layout row of actuator ``i`` if it is a leglab Hill MTC of this layout version, else -1."""
    if lay[passive.H_VERSION] != passive.VERSION:
        return -1
    row = int(lay[passive.H_ROWS]) + passive.ROW * i
    if lay[row] != passive.ROW_MTC:
        return -1
    return row


@njit
def _is_anchor(lay, i):
    return lay[passive.H_VERSION] == passive.VERSION and lay[int(lay[passive.H_ROWS]) + passive.ROW * i] == passive.ROW_ANCHOR


def _find(struct_address: int, arrays: dict, limit: int = 1 << 20, chunk: int = 4096) -> dict:
    """Offsets of the pointer fields whose values are the arrays' data pointers.

    The struct is read in growing chunks so that nothing past the last needed field is touched.  A zero-size
    array (or mjData.buffer) can share its address with the next array; in MuJoCo's struct order it comes
    first, so the last candidate is the field itself.
    """
    want = {name: np.uint64(arr.ctypes.data) for name, arr in arrays.items()}
    size = chunk
    while True:
        blob = np.frombuffer(ctypes.string_at(struct_address, size), dtype=np.uint64)
        hits = {name: np.flatnonzero(blob == v) for name, v in want.items()}
        if all(h.size for h in hits.values()):
            # read one more chunk so that a later twin of a candidate cannot be missed
            blob = np.frombuffer(ctypes.string_at(struct_address, size + chunk), dtype=np.uint64)
            return {name: int(np.flatnonzero(blob == v)[-1]) * 8 for name, v in want.items()}
        size += chunk
        if size > limit:
            missing = [n for n, h in hits.items() if not h.size]
            raise RuntimeError(f"leglab.sim.native: could not locate {missing} in the MuJoCo {mujoco.__version__} "
                               f"structs; use the Python callbacks")


#: the smallest model with every array the native callbacks read (user actuator rows, numeric data, two
#: activation states): the struct offsets are the same for every model, so no leglab model is needed to find them
_PROBE = """
<mujoco>
  <size nuser_actuator="2"/>
  <custom><numeric name="probe" data="1 2"/></custom>
  <worldbody><body><joint name="j" type="slide"/><geom size="0.1" mass="1"/></body></worldbody>
  <actuator><general joint="j" dyntype="user" actdim="2" biastype="user" user="1 2"/></actuator>
</mujoco>
"""


@functools.lru_cache(maxsize=1)
def offsets() -> dict:
    """Byte offsets of the pointer fields used by the native callbacks (found on a probe model)."""
    with compile_guard():   # not while another thread's Python callbacks are installed
        m = mujoco.MjModel.from_xml_string(_PROBE)
    d = mujoco.MjData(m)
    out = _find(m._address, {f: getattr(m, f) for f in _MODEL_FIELDS})
    out.update(_find(d._address, {f: getattr(d, f) for f in _DATA_FIELDS}))
    # nuser_actuator is read from the layout, nu as well: no int fields of the structs are needed
    return out


@functools.lru_cache(maxsize=1)
def callbacks():
    """(act_dyn, act_bias, passive) native callbacks, compiled on first call."""
    o = offsets()
    off_user, off_numeric = o["actuator_user"], o["numeric_data"]
    off_act, off_act_dot, off_ctrl = o["act"], o["act_dot"], o["ctrl"]
    off_len, off_qpos, off_qvel, off_qfrc = o["actuator_length"], o["qpos"], o["qvel"], o["qfrc_passive"]
    off_vel = o["actuator_velocity"]
    big = 1 << 20  # view length for arrays indexed only at layout addresses (no bounds check in cfuncs)

    f64 = _f64
    sig_act = types.float64(types.voidptr, types.voidptr, types.int32)

    @cfunc(sig_act, nopython=True)
    def act_dyn(m, d, i):
        lay = f64(m, off_numeric, big)
        row = _mtc_row(lay, i)
        if row < 0:
            if _is_anchor(lay, i):
                return passive.anchor_rate(lay, f64(d, off_qpos, big), f64(d, off_qvel, big), f64(d, off_act, big),
                                           f64(m, off_numeric, big))
            return 0.0
        nu, nuser = int(lay[passive.H_NU]), int(lay[passive.H_NUSER])
        adr = int(lay[row + passive.R_ACTADR])
        act_dot = f64(d, off_act_dot, adr + 2)
        dg, dl = passive.mtc_dyn(lay, i, f64(m, off_user, nu * nuser)[i * nuser:(i + 1) * nuser],
                                 f64(d, off_act, adr + 2), f64(d, off_ctrl, nu)[i], f64(d, off_len, nu)[i],
                                 f64(d, off_vel, nu)[i], f64(d, off_qpos, big))
        act_dot[adr] = dg
        act_dot[adr + 1] = dl
        return 0.0

    @cfunc(sig_act, nopython=True)
    def act_bias(m, d, i):
        lay = f64(m, off_numeric, big)
        row = _mtc_row(lay, i)
        if row < 0:
            return 0.0
        nu, nuser = int(lay[passive.H_NU]), int(lay[passive.H_NUSER])
        return passive.mtc_bias(lay, i, f64(m, off_user, nu * nuser)[i * nuser:(i + 1) * nuser],
                                f64(d, off_act, int(lay[row + passive.R_ACTADR]) + 2), f64(d, off_len, nu)[i],
                                f64(d, off_vel, nu)[i], f64(d, off_qpos, big))

    @cfunc(types.void(types.voidptr, types.voidptr), nopython=True)
    def passive_cb(m, d):
        lay = f64(m, off_numeric, big)
        if lay[passive.H_VERSION] != passive.VERSION:
            return
        nu, nuser = int(lay[passive.H_NU]), int(lay[passive.H_NUSER])
        numeric = f64(m, off_numeric, big)
        qpos = f64(d, off_qpos, big)
        qvel = f64(d, off_qvel, big)
        qfrc = f64(d, off_qfrc, big)
        act = f64(d, off_act, big)
        if nu > 0:
            user = f64(m, off_user, nu * nuser)
            lengths = f64(d, off_len, nu)
            passive.quadratic_torques(lay, user, nuser, act, lengths, qpos, qfrc)
        passive.apply_laws(lay, qpos, qvel, act, qfrc, numeric)

    return act_dyn, act_bias, passive_cb


def available() -> bool:
    """True if the native callbacks can be built here (offsets found, numba works)."""
    try:
        callbacks()
        return True
    except Exception:
        return False
