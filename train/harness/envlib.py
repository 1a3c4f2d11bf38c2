"""ctypes wrapper of the in-process batched environment build/lib/libpronk_env.so (pke_env.h).

    env = create("go1", n_threads=2)
    s = env.run(targets, actions, mode=0, raw_clip=5.0, max_ticks=2000)
    s["xy_err"], s["result"], ...      # (n,) float64 arrays keyed by pke_field_name(i)

mode 0: raw policy outputs (clipped to +-raw_clip, scaled by the firmware); 1: physical
actions; 2: the compiled-in policy (actions ignored).  Targets (n, 6): dx dy dz [m],
droll dpitch dyaw [rad].  make_env(kind="auto") falls back to the analytic test double
train.harness.fake_env.FakeEnv when the library is missing (never for shipped numbers).
"""

from __future__ import annotations

import ctypes
import os

import numpy as np

from ..protocol import REPO_ROOT
from ..robots import ACTION_DIM, TARGET_DIM

DEFAULT_LIB = os.path.join(REPO_ROOT, "build", "lib", "libpronk_env.so")
_fp = ctypes.POINTER(ctypes.c_float)


def lib_path() -> str:
    """Path of libpronk_env.so (env PRONK_ENV_LIB overrides)."""
    return os.environ.get("PRONK_ENV_LIB", DEFAULT_LIB)


def lib_available() -> bool:
    return os.path.exists(lib_path())


def batch_arrays(targets, actions, mode: int) -> tuple[np.ndarray, np.ndarray]:
    """The (n, 6) targets and (n, 13) actions of a batch as contiguous float32 (zero actions
    for mode 2, the compiled-in policy; ValueError when another mode has none)."""
    t = np.ascontiguousarray(np.atleast_2d(targets), dtype=np.float32)
    n = len(t)
    if actions is None:
        if mode != 2:
            raise ValueError("actions required unless mode == 2")
        a = np.zeros((n, ACTION_DIM), np.float32)
    else:
        a = np.ascontiguousarray(np.atleast_2d(actions), dtype=np.float32)
    assert t.shape == (n, TARGET_DIM) and a.shape == (n, ACTION_DIM), (t.shape, a.shape)
    return t, a


class Env:
    """A pke_pool_t: n_threads worker threads, each with its own sim + firmware core."""

    is_fake = False

    def __init__(
        self, robot: str = "go1", n_threads: int = 2, lib: str | None = None, model_dir: str | None = None
    ):
        self.robot_name = robot
        self._lib = L = ctypes.CDLL(lib or lib_path())
        L.pke_num_fields.restype = ctypes.c_int
        L.pke_field_name.restype = ctypes.c_char_p
        L.pke_field_name.argtypes = [ctypes.c_int]
        L.pke_create.restype = ctypes.c_void_p
        L.pke_create.argtypes = [
            ctypes.c_char_p,
            ctypes.c_char_p,
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_int,
        ]
        L.pke_destroy.argtypes = [ctypes.c_void_p]
        L.pke_set_max_shorten.restype = ctypes.c_int
        L.pke_set_max_shorten.argtypes = [ctypes.c_void_p, ctypes.c_float]
        L.pke_set_land_min_feet.restype = ctypes.c_int
        L.pke_set_land_min_feet.argtypes = [ctypes.c_void_p, ctypes.c_int]
        L.pke_set_check.restype = ctypes.c_int
        L.pke_set_check.argtypes = [ctypes.c_void_p, ctypes.c_int]
        L.pke_set_robot_value.restype = ctypes.c_int
        L.pke_set_robot_value.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_double]
        L.pke_set_perturbation.restype = ctypes.c_int
        L.pke_set_perturbation.argtypes = [
            ctypes.c_void_p,
            ctypes.POINTER(ctypes.c_double),
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_int,
        ]
        L.pke_run.restype = ctypes.c_int
        L.pke_run.argtypes = [
            ctypes.c_void_p,
            ctypes.c_int,
            _fp,
            _fp,
            ctypes.c_int,
            ctypes.c_float,
            ctypes.c_int,
            _fp,
        ]
        L.pke_traj_cols.restype = ctypes.c_int
        L.pke_traj_col_name.restype = ctypes.c_char_p
        L.pke_traj_col_name.argtypes = [ctypes.c_int]
        L.pke_run_traj.restype = ctypes.c_int
        L.pke_run_traj.argtypes = [
            ctypes.c_void_p,
            _fp,
            _fp,
            ctypes.c_int,
            ctypes.c_float,
            ctypes.c_int,
            _fp,
            ctypes.c_int,
            _fp,
        ]
        self.fields = tuple(L.pke_field_name(i).decode() for i in range(L.pke_num_fields()))
        self.traj_cols = tuple(L.pke_traj_col_name(i).decode() for i in range(L.pke_traj_cols()))
        err = ctypes.create_string_buffer(512)
        md = model_dir.encode() if model_dir else None
        # model_dir NULL means sim_host/models relative to the cwd: pass the repo's explicitly
        if md is None:
            md = os.path.join(REPO_ROOT, "sim_host", "models").encode()
        self._pool = L.pke_create(robot.encode(), md, int(n_threads), err, len(err))
        if not self._pool:
            raise RuntimeError(f"pke_create({robot!r}) failed: {err.value.decode(errors='replace')}")
        self.episodes = 0
        self.check = True
        self.perturbation = {}

    def close(self):
        if getattr(self, "_pool", None):
            self._lib.pke_destroy(self._pool)
            self._pool = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def _summary(self, out: np.ndarray) -> dict:
        return {name: out[:, i].astype(np.float64) for i, name in enumerate(self.fields)}

    def _set_max_shorten(self, max_shorten: float):
        if self._lib.pke_set_max_shorten(self._pool, float(max_shorten)) != 0:
            raise ValueError(f"max_shorten {max_shorten} outside [0, 0.75] (PK_SHORTEN_MAX)")

    def set_land_min_feet(self, n: int):
        """Training knob: later jumps split the landing balance on n loaded feet (2, 3 or 4;
        0 = the robot struct's own value, which the firmware flies)."""
        if self._lib.pke_set_land_min_feet(self._pool, int(n)) != 0:
            raise ValueError(f"land_min_feet {n} not in 0 (robot default), 2, 3, 4")

    def set_check(self, on: bool):
        """Research knob (pke_set_check): False flies every plan of later runs without the
        firmware's predictive refusals (lift-off speed cap, ballistic test, the check's
        samples); True (the default) is the firmware as shipped."""
        if self._lib.pke_set_check(self._pool, int(bool(on))) != 0:
            raise ValueError(f"pke_set_check({on!r}) failed")
        self.check = bool(on)

    def set_robot_value(self, name: str, value: float, index: int = 0):
        """Research knob (pke_set_robot_value): entry `index` of the float robot-struct field
        `name` as the firmware sees it in later runs (a check margin, say; the simulated robot
        is unchanged).  value None restores the robot's own value."""
        v = float("nan") if value is None else float(value)
        if self._lib.pke_set_robot_value(self._pool, name.encode(), int(index), v) != 0:
            raise ValueError(f"robot field {name!r}[{index}] is not a float field of {self.robot_name}")

    def set_perturbation(self, **kw):
        """A robot that is not the model for later runs (pke_set_perturbation): the sim core's
        fields by name (contracts.perturbations(): mass_scale, com_x, com_y, friction,
        motor_scale, contact_tc, slope_x, slope_y), each its nominal value or inside its
        range; fields not named are nominal, so set_perturbation() is the model itself.  The
        firmware is not told.  ValueError for an unknown name or a value out of range."""
        from ..contracts import perturbations

        table = perturbations()
        unknown = sorted(set(kw) - set(table))
        if unknown:
            raise ValueError(f"unknown perturbation {unknown}; one of {list(table)}")
        vals = [float(kw.get(k, f["nominal"])) for k, f in table.items()]
        err = ctypes.create_string_buffer(256)
        arr = (ctypes.c_double * len(vals))(*vals)
        if self._lib.pke_set_perturbation(self._pool, arr, len(vals), err, len(err)) != 0:
            raise ValueError(err.value.decode(errors="replace"))
        self.perturbation = {k: float(v) for k, v in kw.items()}

    def run(
        self,
        targets,
        actions=None,
        mode: int = 0,
        raw_clip: float = 5.0,
        max_ticks: int = 2000,
        max_shorten: float = 0.0,
    ) -> dict:
        """Run n whole jumps; returns {field name: (n,) float64}.

        max_shorten > 0: a refused flat policy plan (mode 2) may be flown up to this much
        shorter (pk_jump_cmd_t.max_shorten; field `scale` = the fraction flown)."""
        t, a = batch_arrays(targets, actions, mode)
        n = len(t)
        out = np.zeros((n, len(self.fields)), np.float32)
        self._set_max_shorten(max_shorten)
        rc = self._lib.pke_run(
            self._pool,
            n,
            t.ctypes.data_as(_fp),
            a.ctypes.data_as(_fp),
            int(mode),
            float(raw_clip),
            int(max_ticks),
            out.ctypes.data_as(_fp),
        )
        if rc != 0:
            raise RuntimeError(f"pke_run returned {rc}")
        self.episodes += n
        return self._summary(out)

    def run_traj(
        self,
        target,
        action=None,
        mode: int = 0,
        raw_clip: float = 5.0,
        max_ticks: int = 2000,
        max_rows: int = 4000,
        max_shorten: float = 0.0,
    ):
        """One episode with its per-tick trajectory: ({column: (ticks,)}, {field: float})."""
        t = np.ascontiguousarray(np.asarray(target, np.float32).reshape(TARGET_DIM))
        a = np.ascontiguousarray(
            np.zeros(ACTION_DIM, np.float32)
            if action is None
            else np.asarray(action, np.float32).reshape(ACTION_DIM)
        )
        rows = np.zeros((max_rows, len(self.traj_cols)), np.float32)
        summ = np.zeros((1, len(self.fields)), np.float32)
        self._set_max_shorten(max_shorten)
        m = self._lib.pke_run_traj(
            self._pool,
            t.ctypes.data_as(_fp),
            a.ctypes.data_as(_fp),
            int(mode),
            float(raw_clip),
            int(max_ticks),
            rows.ctypes.data_as(_fp),
            max_rows,
            summ.ctypes.data_as(_fp),
        )
        if m < 0:
            raise RuntimeError(f"pke_run_traj returned {m}")
        self.episodes += 1
        cols = {name: rows[:m, i].astype(np.float64) for i, name in enumerate(self.traj_cols)}
        return cols, {k: v[0] for k, v in self._summary(summ).items()}


def create(robot: str = "go1", n_threads: int = 2, **kw) -> Env:
    """The real environment (raises if the library is missing)."""
    return Env(robot, n_threads, **kw)


def make_env(robot: str = "go1", n_threads: int = 2, kind: str = "auto", quiet: bool = False):
    """kind "real" | "fake" | "auto" (real if build/lib/libpronk_env.so exists, else fake)."""
    if kind == "real" or (kind == "auto" and lib_available()):
        return create(robot, n_threads)
    if kind not in ("auto", "fake"):
        raise ValueError(f"unknown env kind {kind!r}")
    if not quiet:
        print(
            f"[envlib] NOTICE: {lib_path()} not found or fake requested: using the analytic "
            "TEST DOUBLE train.fake_env (numbers are not physical)"
        )
    from .fake_env import FakeEnv

    return FakeEnv(robot, n_threads)
