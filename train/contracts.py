"""The contracts Python shares with C, read from the environment library (pke_env.h).

Enumerations (the firmware's phases, results and reasons of pk_codes.h, the episode outcome
of PKE_OUTCOME_LIST, the action vector PK_ACTION_LIST and the target fields PK_TARGET_FIELDS
of pk_types.h), named constants (settle ticks, fall angle, the action / target / observation
dimensions, the policy ABI and MLP limits, ...) and the robot struct (PK_ROBOT_FIELDS in
pk_robot.h) are defined once in C and exported by build/lib/libpronk_env.so; nothing here
retypes them.  Without the library every reader raises RuntimeError saying to run make (the
modules that read a contract at import time - protocol, robots, policy_net - need it built).

    enum_names("phase")          -> ("stand", "thrust", ...)
    enum_names("action")         -> ("T_th", "r", "theta", ...)   (pk_action_index_t order)
    constant("settle_ticks")     -> 600.0
    integer("obs_dim")           -> 10
    robot_params("go1")          -> {"mass": 13.0994, "q_min": [...], ...}
    perturbations()["friction"]  -> {"nominal": 0.8, "lo": 0.4, "hi": 1.0, ...}
"""

from __future__ import annotations

import ctypes
import functools
import os

import numpy as np

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_LIB = os.path.join(REPO_ROOT, "build", "lib", "libpronk_env.so")


def lib_path() -> str:
    """Path of libpronk_env.so (env PRONK_ENV_LIB overrides)."""
    return os.environ.get("PRONK_ENV_LIB", DEFAULT_LIB)


@functools.cache
def lib() -> ctypes.CDLL:
    """The loaded library, with the contract functions' signatures set."""
    path = lib_path()
    if not os.path.exists(path):
        raise RuntimeError(
            f"{path} is missing: run make (the robot constants, enumerations and "
            "scoring come from the environment library)"
        )
    L = ctypes.CDLL(path)
    c_int, c_char_p, c_dp = ctypes.c_int, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)
    sigs = {
        "pke_enum_count": (c_int, [c_char_p]),
        "pke_enum_name": (c_char_p, [c_char_p, c_int]),
        "pke_num_constants": (c_int, []),
        "pke_constant_name": (c_char_p, [c_int]),
        "pke_constant": (c_int, [c_char_p, c_dp]),
        "pke_robot_num_fields": (c_int, []),
        "pke_robot_field_name": (c_char_p, [c_int]),
        "pke_robot_field_kind": (c_char_p, [c_int]),
        "pke_robot_field_count": (c_int, [c_int]),
        "pke_robot_field_unit": (c_char_p, [c_int]),
        "pke_robot_list": (c_char_p, [c_int]),
        "pke_robot_values": (c_int, [c_char_p, c_int, c_dp, c_int]),
        "pke_perturb_count": (c_int, []),
        "pke_perturb_name": (c_char_p, [c_int]),
        "pke_perturb_unit": (c_char_p, [c_int]),
        "pke_perturb_what": (c_char_p, [c_int]),
        "pke_perturb_range": (c_int, [c_int, c_dp]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(L, name)
        f.restype, f.argtypes = res, args
    return L


@functools.cache
def enum_names(kind: str) -> tuple:
    """Names of an enumeration in value order: "phase", "result", "reason", "outcome",
    "action", "target"."""
    L = lib()
    n = L.pke_enum_count(kind.encode())
    if n < 0:
        raise KeyError(f"no enumeration {kind!r} in the environment library")
    return tuple(L.pke_enum_name(kind.encode(), i).decode() for i in range(n))


def enum_value(kind: str, name: str) -> int:
    """The value of one enumerator by name."""
    return enum_names(kind).index(name)


@functools.cache
def constants() -> dict:
    """Every named constant the library exports, {name: float}."""
    L = lib()
    out = {}
    for i in range(L.pke_num_constants()):
        name = L.pke_constant_name(i).decode()
        v = ctypes.c_double()
        L.pke_constant(name.encode(), ctypes.byref(v))
        out[name] = v.value
    return out


def constant(name: str) -> float:
    return constants()[name]


def integer(name: str) -> int:
    """A constant that is a count or a code (a dimension, the ABI, ...), as an int."""
    v = constant(name)
    if v != int(v):
        raise ValueError(f"constant {name!r} = {v} is not an integer")
    return int(v)


@functools.cache
def perturbations() -> dict:
    """The sim core's perturbation table (PKS_PERTURB_FIELDS in sim_host/core/pks_sim.h), in
    its order: {name: {"nominal", "lo", "hi", "unit", "what"}}."""
    L, out = lib(), {}
    for i in range(L.pke_perturb_count()):
        r = (ctypes.c_double * 3)()
        L.pke_perturb_range(i, r)
        out[L.pke_perturb_name(i).decode()] = {
            "nominal": r[0],
            "lo": r[1],
            "hi": r[2],
            "unit": L.pke_perturb_unit(i).decode(),
            "what": L.pke_perturb_what(i).decode(),
        }
    return out


def robot_names() -> tuple:
    L, out, i = lib(), [], 0
    while L.pke_robot_list(i) is not None:
        out.append(L.pke_robot_list(i).decode())
        i += 1
    return tuple(out)


@functools.cache
def robot_fields() -> tuple:
    """(name, kind, count, unit) of every pk_robot_t field, in declaration order."""
    L = lib()
    return tuple(
        (
            L.pke_robot_field_name(i).decode(),
            L.pke_robot_field_kind(i).decode(),
            L.pke_robot_field_count(i),
            L.pke_robot_field_unit(i).decode(),
        )
        for i in range(L.pke_robot_num_fields())
    )


def _decimal(v: float) -> float:
    """A float32 field value as the decimal the C source spells (its shortest float32 repr)
    read as float64, e.g. 0.3211f -> 0.3211: the numbers Python has always used."""
    return float(str(np.float32(v)))


@functools.cache
def robot_params(robot: str) -> dict:
    """All fields of the robot's pk_robot_t: floats (f32), ints (i32), [kp, kd] (gain),
    lists for arrays (hip_pos flattened to 12), the name string."""
    L = lib()
    if robot not in robot_names():
        raise ValueError(f"unknown robot {robot!r} ({', '.join(robot_names())})")
    out = {}
    for i, (name, kind, count, _unit) in enumerate(robot_fields()):
        if kind == "str":
            out[name] = robot
            continue
        buf = (ctypes.c_double * count)()
        n = L.pke_robot_values(robot.encode(), i, buf, count)
        if n != count:
            raise RuntimeError(f"pke_robot_values({robot!r}, {name}) returned {n}, expected {count}")
        vals = [int(v) for v in buf] if kind == "i32" else [_decimal(v) for v in buf]
        out[name] = vals[0] if count == 1 and kind != "gain" else vals
    return out
