"""Junk fed to every public constructor, keyword and command of alloc (run by test_junk.py).

`python tests/junk_worker.py GROUP` runs the hypothesis property of one API area:

    hexa_construct  Hexacopter(...), WCA(...), CCA(...) and a few wild commands on each
    hexa_allocate   WCA/CCA .allocate and .allocate_batch with junk commands
    hexa_out        .allocate_batch(commands, out=...) with junk, re-typed, resized,
                    read-only and aliased outputs
    reachable       reachable(vehicle, thrust, yaw_reserve)
    tilt_vehicle    Rotor(...), TiltRotorVehicle(rotors), TiltRotorVehicle.regular(...)
    tilt_settings   TiltAllocator / TiltRelaxed settings, TiltPseudoInverse(vehicle)
    tilt_allocate   the three tilt allocators' .allocate and .allocate_batch, in sequence

The property, for every call: it returns a valid result or raises an `alloc.AllocError`.
Anything else fails: another exception (TypeError, OverflowError, a plain ValueError, a pyo3
PanicException, which is a BaseException), a crash, a hang. A result is valid when every
float in it is finite, its arrays have the documented shapes and dtypes, speeds and tilts are
within the vehicle's limits, `omega_sq == omega**2`, the thrust and wrench agree with the
speeds, and it equals the result of the same command given as a C-contiguous float64 array.
A value with no valid reading (see `real_array`: strings and bytes are not numbers, complex
values are not real, a command holds finite numbers in its documented shape) must be refused.

Each example runs in a forked child, so a segfault, abort or SIGILL is a failure hypothesis
shrinks like any other. A call running longer than JUNK_HANG_SECONDS (5 s; normal examples
take milliseconds) is killed and reported as a hang, with the call, but not shrunk (every try
would hang again); later calls of the same API are cut off after 1 s.

Hypothesis stops exploring soon after it finds a bug, so the group runs in rounds: each round
goes on past the kinds of failure reported by the earlier ones, and looks for new kinds, until
a round passes, JUNK_MAX_ROUNDS (8) or, once something failed, JUNK_GROUP_BUDGET (12 s). Only
the kinds reported can vary with the machine's speed; whether the group fails cannot. Exit
status 0: no failure; 1: failures, each printed with its falsifying example; 2: usage.
JUNK_EXAMPLES_SCALE=10 runs ten times the examples.
"""

from __future__ import annotations

import copy
import gc
import json
import math
import numbers
import os
import select
import signal
import sys
import tempfile
import time
import traceback
import warnings
from decimal import Decimal
from fractions import Fraction

import numpy as np
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import alloc

HANG_SECONDS = float(os.environ.get("JUNK_HANG_SECONDS", "5"))
KNOWN_HANG_SECONDS = 1.0  # for an API that hung already
SETTINGS = settings(
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=False,
    report_multiple_bugs=True,
    suppress_health_check=list(HealthCheck),
    phases=(Phase.explicit, Phase.generate, Phase.shrink),
)
RTOL_HEXA = 1e-9
RTOL_TILT = 1e-7
TINY = 1e-300  # absolute slack for subnormal round-off in the consistency checks
STATUSES = ("solved", "saturated", "max_iterations", "max_time", "numerical_error")


# --------------------------------------------------------------------------------------------
# Junk objects with stable reprs (the falsifying examples must read the same on every run)


class Named:
    """An opaque object printed as `name`."""

    def __init__(self, name: str):
        self.name = name

    def __repr__(self) -> str:
        return self.name


OMIT = Named("<omitted>")
DUCARD_SPEC = Named("Hexacopter.ducard_hua_2023()")
NERY_SPEC = Named("TiltRotorVehicle.nery_bezerra_santos()")


class HexaSpec(dict):
    """Keyword arguments of a Hexacopter the group builds (not junk itself)."""


class TiltSpec(dict):
    """Keyword arguments of `TiltRotorVehicle.regular`, or `rotors`: a list of Rotor specs."""


class Made(Named):
    """An API object built in the child (vehicles, results) for use as a junk argument."""

    def __init__(self, name: str, make):
        super().__init__(name)
        self.make = make


class Frac(Named):
    """A fraction of the vehicle's range, resolved in the child (a thrust or yaw reserve)."""

    def __init__(self, f: float):
        super().__init__(f"Frac({f!r})")
        self.f = f


class FloatLike(Named):
    """An object with `__float__`, as Fraction and Decimal have; `None` makes it raise."""

    def __init__(self, value: float | None):
        super().__init__(f"FloatLike({value!r})")
        self.value = value

    def __float__(self) -> float:
        if self.value is None:
            raise RuntimeError("FloatLike refuses")
        return self.value


class BadSequence(Named):
    """Claims `n` items; item `bad` and later raise `error`."""

    def __init__(self, n: int, bad: int, error: type[Exception]):
        super().__init__(f"BadSequence(len={n}, raises {error.__name__} at {bad})")
        self.n, self.bad, self.error = n, bad, error

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i):
        if not isinstance(i, int) or i >= self.bad:
            raise self.error(i)
        return 1.0


def _hexa():
    return alloc.Hexacopter.ducard_hua_2023()


def _tilt():
    return alloc.TiltRotorVehicle.nery_bezerra_santos()


SPECIAL_FLOATS = (0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e-12, 0.5, 1.0)
SPECIAL_FLOATS += (-1.0, 3.0, 1e12, 1e300, 1.7e308, -1.7e308, sys.float_info.max)
SPECIAL_FLOATS += (-sys.float_info.max,)
NON_FINITE = (math.nan, math.inf, -math.inf)
# Real numbers in unusual types, then values that are not real numbers
ODD_NUMBERS = (True, False, 0, 1, -1, 2**62, 10**12, 10**400, -(10**400), Fraction(1, 3))
ODD_NUMBERS += (Decimal("0.1"), Decimal("NaN"), Decimal("-Infinity"), np.float16(0.5))
ODD_NUMBERS += (np.float32(3.5), np.int8(-3), np.uint64(2**64 - 1), np.bool_(True))
ODD_NUMBERS += (np.array(2.5), np.array([2.5]), FloatLike(0.25), FloatLike(math.nan))
JUNK_OBJECTS = (None, "", "1.5", "nan", "soc", b"", b"1.5", b"\x00" * 8)
JUNK_OBJECTS += (bytearray(b"\x01\x02\x03\x04"), memoryview(b"abcd"), {}, {"value": 1.0}, set())
JUNK_OBJECTS += (frozenset({1.0}), 1j, complex(2.0, 0.0), np.complex128(1.5))
JUNK_OBJECTS += (np.datetime64("2020-01-01"), np.timedelta64(5, "s"), [], [1.0], [[1.0]])
JUNK_OBJECTS += ((1.0, 2.0), np.array([1.0, 2.0]), np.zeros((2, 2)), np.array("1.5"))
JUNK_OBJECTS += (np.array(None, dtype=object), FloatLike(None), BadSequence(4, 2, RuntimeError))
JUNK_OBJECTS += (BadSequence(6, 0, IndexError), Named("Opaque()"), Ellipsis)
JUNK_OBJECTS += (Made("Hexacopter.ducard_hua_2023()", _hexa),)
JUNK_OBJECTS += (Made("TiltRotorVehicle.nery_bezerra_santos()", _tilt),)
# Anything but a vehicle, as the vehicle argument
HEXA_JUNK = (None, "ducard_hua_2023", 1.0, {"mu": 1.0})
HEXA_JUNK += (Made("TiltRotorVehicle.nery_bezerra_santos()", _tilt),)
HEXA_JUNK += (Made("WCA(Hexacopter.ducard_hua_2023())", lambda: alloc.WCA(_hexa())),)
HEXA_JUNK += (Made("Hexacopter (the class)", lambda: alloc.Hexacopter),)
HEXA_JUNK += (Made("[Hexacopter.ducard_hua_2023()]", lambda: [_hexa()]),)
HEXA_JUNK += (
    Made("WCA(...).allocate([30, 0, 0, 0])", lambda: alloc.WCA(_hexa()).allocate([30, 0, 0, 0])),
)
TILT_JUNK = (None, "nery_bezerra_santos", 6, Made("Hexacopter.ducard_hua_2023()", _hexa))
TILT_JUNK += (Made("TiltRotorVehicle (the class)", lambda: alloc.TiltRotorVehicle),)
TILT_JUNK += (Made("[TiltRotorVehicle.nery_bezerra_santos()]", lambda: [_tilt()]),)
TILT_JUNK += (Made("nery_bezerra_santos().rotors", lambda: _tilt().rotors),)
TILT_JUNK += (
    Made("TiltPseudoInverse(nery_bezerra_santos())", lambda: alloc.TiltPseudoInverse(_tilt())),
)


# --------------------------------------------------------------------------------------------
# The oracle: the one valid reading of a value, or Junk when it has none


class Junk(Exception):
    """The value has no valid reading: the API must refuse it with an AllocError."""


def real_scalar(x) -> float:
    """The value of a real number (bool, int, float, Fraction, Decimal, NumPy real scalar, an
    object with `__float__`); Junk for strings, bytes, complex values, dates and the rest."""
    if isinstance(x, (str, bytes, complex, np.complexfloating, np.datetime64, np.timedelta64)):
        raise Junk(f"{type(x).__name__} is not a real number")
    if isinstance(x, (numbers.Real, Decimal, np.bool_, FloatLike)):
        try:
            return float(x)
        except OverflowError:
            return math.inf if x > 0 else -math.inf
        except Exception as e:
            raise Junk(f"float({x!r}) raises {type(e).__name__}") from None
    raise Junk(f"{type(x).__name__} is not a real number")


def real_array(x) -> np.ndarray:
    """`x` read as an array of real numbers (an ndarray of a bool, integer or float dtype, an
    object array or nested lists/tuples of real numbers, or a real scalar as a 0-d array)."""
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "biuf":
            return x.astype(np.float64)
        if x.dtype.kind == "O":
            return np.array([real_scalar(v) for v in x.reshape(-1)], dtype=float).reshape(x.shape)
        raise Junk(f"dtype {x.dtype.str} is not real")
    if isinstance(x, (list, tuple)):
        parts = [real_array(v) for v in x]
        if len({p.shape for p in parts}) > 1:
            raise Junk("ragged sequence")
        return np.stack(parts) if parts else np.zeros(0)
    return np.array(real_scalar(x))


def command_reading(x, n: int, batch: bool) -> np.ndarray:
    """A command `(n,)` or a batch `(k, n)` of finite numbers, as C-contiguous float64."""
    a = real_array(x)
    if batch and not (a.ndim == 2 and a.shape[1] == n):
        raise Junk(f"shape {a.shape} is not (k, {n})")
    if not batch and a.shape != (n,):
        raise Junk(f"shape {a.shape} is not ({n},)")
    if not np.isfinite(a).all():
        raise Junk("not finite")
    return np.ascontiguousarray(a)


def vector_reading(x, shapes: tuple[tuple[int, ...], ...], optional: bool = False):
    """An array parameter (a position, weights): None means the default when optional."""
    if x is None and optional:
        return None
    a = real_array(x)
    if a.shape not in shapes:
        raise Junk(f"shape {a.shape} is not one of {shapes}")
    return a


def real_param(x, optional: bool = False):
    """A real parameter: a real scalar or a real array of one element; None when optional."""
    if x is None and optional:
        return None
    if isinstance(x, np.ndarray):
        if x.size == 1 and x.dtype.kind in "biuf":
            return float(x.reshape(()))
        raise Junk(f"an array of shape {x.shape} and dtype {x.dtype.str} is not a real number")
    return real_scalar(x)


def count_param(x):
    """A count (n, facets, max_iter): a non-negative integer; an integral float may do."""
    if isinstance(x, (np.datetime64, np.timedelta64)):
        raise Junk(f"{type(x).__name__} is not a count")
    if isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "biu":
        x = x.item()
    if isinstance(x, (numbers.Integral, np.bool_)):
        v = int(x)
    elif isinstance(x, float) and math.isfinite(x) and x.is_integer():
        v = int(x)
    else:
        raise Junk(f"{x!r} is not a non-negative integer")
    if v < 0:
        raise Junk(f"{v} is negative")
    return v


def enum_param(x, names: tuple[str, ...], optional: bool = True):
    """One of `names` (None: the default, when optional)."""
    if (x is None and optional) or (isinstance(x, str) and x in names):
        return x
    raise Junk(f"{x!r} is not one of {names}")


def reading(fn, *args, **kwargs):
    """(value, None) or (None, why it is junk)."""
    try:
        return fn(*args, **kwargs), None
    except Junk as e:
        return None, str(e)


def first_junk(*reasons):
    return next((r for r in reasons if r is not None), None)


def resolve(x):
    return x.make() if isinstance(x, Made) else x


# --------------------------------------------------------------------------------------------
# Strategies


log_positive = st.floats(-320.0, 308.0).map(lambda e: 10.0**e)
signed_magnitude = st.builds(
    lambda s, e: s * 10.0**e, st.sampled_from((1.0, -1.0)), st.floats(-323.9, 308.2)
)
finite = st.one_of(
    st.sampled_from(SPECIAL_FLOATS),
    signed_magnitude,
    st.floats(-100.0, 100.0),
    st.floats(allow_nan=False, allow_infinity=False),
)
param_values = st.one_of(
    log_positive,
    log_positive,
    log_positive,
    st.sampled_from(SPECIAL_FLOATS + NON_FINITE),
    st.sampled_from(ODD_NUMBERS),
    st.sampled_from(JUNK_OBJECTS),
)
count_values = st.one_of(
    st.integers(0, 12),
    st.sampled_from((2**31 - 1, 2**32 - 1, 2**32, 2**62, 2**64, 10**12, -1, -(2**63))),
    st.sampled_from((8.0, 8.5, math.nan, True, np.int64(6), np.uint8(3), np.array(4))),
    st.sampled_from(JUNK_OBJECTS),
)
python_scalars = st.one_of(
    finite,
    finite,
    finite.map(Fraction),
    finite.map(Decimal),
    finite.map(np.float64),
    st.integers(-(2**70), 2**70),
    st.sampled_from(ODD_NUMBERS),
    st.sampled_from(JUNK_OBJECTS),
)

REAL_DTYPES = tuple("float64 bool int8 int16 int32 int64 uint8 uint16 uint32 uint64".split())
REAL_DTYPES += ("float16", "float32", ">f8", ">i4", "<f4")
JUNK_DTYPES = ("complex64", "complex128", ">c16", "U32", "S32", "M8[s]", "m8[ms]", "V8")
FORMS = ("float64",) * 4 + ("real",) * 2 + ("python",) * 2 + ("object", "junk dtype", "ragged")
FORMS += ("junk object",)
LAYOUTS = ("as is",) * 3 + ("fortran", "strided", "reversed", "read-only", "byte-swapped")
LAYOUTS += ("broadcast", "padded", "list", "tuple", "scalars", "nested")


def command_shapes(n: int, batch: bool, rows: int):
    good = st.tuples(st.integers(0, rows), st.just(n)) if batch else st.just((n,))
    bad = st.one_of(
        st.just(()),
        st.tuples(st.integers(0, 8)),
        st.tuples(st.integers(0, 3), st.integers(0, 8)),
        st.tuples(st.integers(0, 2), st.integers(0, 2), st.integers(0, 6)),
    )
    return st.one_of(good, good, good, bad)


@st.composite
def layouts(draw, a: np.ndarray):
    """The array `a` in another memory layout or container (its values as they are)."""
    how = draw(st.sampled_from(LAYOUTS))
    if how == "fortran":
        return np.asfortranarray(a)
    if how == "read-only":
        a = a.copy()
        a.flags.writeable = False
        return a
    if how == "byte-swapped":
        if a.dtype.kind in "biufcmMU" and a.dtype.itemsize > 1:
            return a.astype(a.dtype.newbyteorder())
        return a
    if how == "list":
        return a.tolist()
    if how == "nested":
        return [a.tolist()]
    if a.ndim == 0:
        return a
    if how == "strided":
        return np.repeat(a, 2, axis=-1)[..., ::2]
    if how == "reversed":
        return a[::-1].copy()[::-1]
    if how == "broadcast" and a.shape[0] > 0:
        return np.broadcast_to(a[:1], a.shape)
    if how == "padded":
        big = np.zeros((*a.shape[:-1], a.shape[-1] + 1), dtype=a.dtype)
        big[..., 1:] = a
        return big[..., 1:]
    if how == "tuple":
        return tuple(a.tolist())
    if how == "scalars":
        return list(a)
    return a


def _nested(draw, shape, elements):
    if not shape:
        return draw(elements)
    return [_nested(draw, shape[1:], elements) for _ in range(shape[0])]


@st.composite
def command_inputs(draw, n: int, batch: bool, rows: int = 10, values=finite):
    """What a caller might pass as a command of `n` components (`batch`: `(k, n)`): mostly
    well-formed numbers in any dtype and layout, sometimes junk."""
    shape = draw(command_shapes(n, batch, rows))
    form = draw(st.sampled_from(FORMS))
    size = math.prod(shape)
    if form == "float64":
        a = draw(hnp.arrays(np.float64, shape, elements=values))
        if size and draw(st.integers(0, 5)) == 0:
            a.flat[draw(st.integers(0, size - 1))] = draw(st.sampled_from(NON_FINITE))
        return draw(layouts(a))
    if form == "real":
        dtype = np.dtype(draw(st.sampled_from(REAL_DTYPES)))
        if dtype.kind == "f" and draw(st.integers(0, 3)):
            elements = hnp.from_dtype(dtype, allow_nan=False, allow_infinity=False)
        else:
            elements = hnp.from_dtype(dtype)
        return draw(layouts(draw(hnp.arrays(dtype, shape, elements=elements))))
    if form == "junk dtype":
        dtype = np.dtype(draw(st.sampled_from(JUNK_DTYPES)))
        if dtype.kind == "V":
            a = np.zeros(shape, dtype=dtype)
        elif dtype.kind in "US":
            text = st.one_of(values.map(repr), hnp.from_dtype(dtype))
            if dtype.kind == "S":
                text = st.one_of(values.map(lambda v: repr(v).encode()), hnp.from_dtype(dtype))
            a = draw(hnp.arrays(dtype, shape, elements=text))
        elif dtype.kind == "c" and draw(st.booleans()):
            a = draw(hnp.arrays(dtype, shape, elements=values.map(complex)))
        else:
            a = draw(hnp.arrays(dtype, shape))
        return draw(layouts(a))
    if form == "object":
        a = np.empty(size, dtype=object)
        scalars = st.one_of(values, values, st.sampled_from(ODD_NUMBERS), python_scalars)
        for i in range(size):
            a[i] = draw(scalars)
        return draw(layouts(a.reshape(shape)))
    if form == "python":
        lst = _nested(draw, shape, st.one_of(values, values, values, python_scalars))
        return tuple(lst) if isinstance(lst, list) and draw(st.booleans()) else lst
    if form == "ragged":
        lst = _nested(draw, shape, values)
        if isinstance(lst, list) and lst and isinstance(lst[0], list):
            lst[0] = [*lst[0], 1.0] if draw(st.booleans()) else lst[0][:-1]
        elif isinstance(lst, list):
            lst = [*lst, [1.0, 2.0]]
        return lst
    return draw(
        st.one_of(
            st.sampled_from(JUNK_OBJECTS),
            st.sampled_from(
                (bytes(n), bytes(range(1, n + 1)), bytearray(n), memoryview(bytes(range(n))))
            ),
            st.sampled_from((bytes(8 * n), ", ".join(["1"] * n), [bytes(n)], [b"1"] * n)),
        )
    )


def scaled(base: dict, exponent: int = 30):
    """`base` with each parameter multiplied by 10**e, e uniform in [-exponent, exponent]."""
    return st.fixed_dictionaries(
        {
            k: st.integers(-exponent, exponent).map(lambda e, v=v: v * 10.0**e)
            for k, v in base.items()
        }
    )


@st.composite
def tweaked(draw, base: dict, junk: dict, most: int):
    """`base` with up to `most` of its entries replaced by draws from `junk` (shrinks to base)."""
    keys = draw(st.lists(st.sampled_from(sorted(junk)), max_size=most, unique=True))
    return {**base, **{k: draw(junk[k]) for k in keys}}


DUCARD = {
    "mu": 1.55899e-5,
    "kappa": 2.62212e-7,
    "arm": 0.277,
    "omega_min": 209.4395,
    "omega_max": 837.758,
}
NERY = {
    "n": 6,
    "arm": 0.25,
    "kf": 2.5e-5,
    "kt": 5e-7,
    "omega_min": 100.0,
    "omega_max": 500.0,
    "tilt_max": math.pi / 3,
}


@st.composite
def extreme_hexa(draw):
    """A well-formed vehicle whose parameters are log-uniform in [1e-320, 1e308]."""
    p = {k: draw(log_positive) for k in ("mu", "kappa", "arm")}
    p["omega_min"] = draw(st.one_of(st.just(0.0), log_positive))
    ratio = 10.0 ** draw(st.floats(0.0, 308.0))
    p["omega_max"] = min(max(p["omega_min"], 1e-300) * ratio, 1.7e308)
    return p


hexa_specs = st.one_of(
    st.just(DUCARD_SPEC),
    scaled(DUCARD, 10).map(HexaSpec),
    scaled(DUCARD, 100).map(HexaSpec),
    extreme_hexa().map(HexaSpec),
)
HEXA_METHODS = ("WCA", "WCA(yaw_reserve=0.3 max, mode='edge')", "WCA(yaw_reserve=0.1 max)", "CCA")
yaw_values = st.one_of(
    st.just(OMIT),
    st.just(None),
    st.floats(0.0, 1.2).map(Frac),
    param_values,
)
mode_values = st.one_of(
    st.just(OMIT),
    st.sampled_from((None, "interpolated", "edge", "Edge", "", b"edge", np.str_("edge"), 3)),
    st.sampled_from(JUNK_OBJECTS),
)


@st.composite
def tilt_regular_specs(draw):
    """`regular` keyword arguments: the paper's, scaled, or log-uniform."""
    base = draw(st.one_of(st.just(NERY), scaled({k: v for k, v in NERY.items() if k != "n"})))
    p = {**NERY, **base}
    if draw(st.booleans()):
        p.update({k: draw(log_positive) for k in ("arm", "kf", "kt", "omega_min")})
        p["omega_max"] = min(p["omega_min"] * 10.0 ** draw(st.floats(0.0, 30.0)), 1.7e308)
    p["n"] = draw(st.integers(3, 8))
    p["tilt_max"] = min(p["tilt_max"], draw(st.floats(0.0, 1.5707963267948)))
    return p


@st.composite
def rotor_specs(draw, junk: bool):
    """`Rotor` arguments: a plausible rotor on a circle, some entries junk when `junk`."""
    psi = draw(st.floats(0.0, 6.283))
    radius = draw(st.one_of(st.floats(0.05, 2.0), log_positive))
    z = draw(st.floats(-0.5, 0.5))
    position = [radius * math.cos(psi), radius * math.sin(psi), z]
    spec = {
        "position": position,
        "kf": 2.5e-5 * 10.0 ** draw(st.integers(-5, 5)),
        "kt": 5e-7 * 10.0 ** draw(st.integers(-5, 5)),
        "omega_min": 100.0,
        "omega_max": 500.0 * 10.0 ** draw(st.integers(0, 5)),
        "tilt_max": draw(st.floats(0.0, 1.5)),
        "spin": draw(st.sampled_from((1.0, -1.0, 1, -1))),
        "orientation": draw(st.one_of(st.just(OMIT), st.just(None), angles)),
    }
    if not junk:
        return spec
    return draw(
        tweaked(
            spec,
            {
                "position": command_inputs(3, batch=False),
                "orientation": st.one_of(command_inputs(3, batch=True, rows=4), angles),
                "spin": st.one_of(param_values, st.sampled_from((0.0, 2.0, -1.0000001))),
                **{k: param_values for k in ("kf", "kt", "omega_min", "omega_max", "tilt_max")},
            },
            most=3,
        )
    )


angles = st.tuples(st.floats(-3.2, 3.2), st.floats(-1.6, 1.6), st.floats(-3.2, 3.2)).map(
    lambda t: ("rotation", *t)
)


def rotation(a: float, b: float, c: float) -> np.ndarray:
    """Rz(a) Ry(b) Rx(c)."""
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    cc, sc = math.cos(c), math.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


tilt_specs = st.one_of(
    st.just(NERY_SPEC),
    tilt_regular_specs().map(TiltSpec),
    st.lists(rotor_specs(junk=False), min_size=4, max_size=8).map(lambda r: TiltSpec(rotors=r)),
)
TILT_METHODS = {
    "TiltAllocator": lambda v: alloc.TiltAllocator(v),
    "TiltAllocator(thrust_set='polytope')": lambda v: alloc.TiltAllocator(v, "polytope"),
    "TiltAllocator(smoothing=1.0, shortcut=False)": lambda v: alloc.TiltAllocator(
        v, smoothing=1.0, shortcut=False
    ),
    "TiltAllocator(active_set=False)": lambda v: alloc.TiltAllocator(v, active_set=False),
    "TiltRelaxed": lambda v: alloc.TiltRelaxed(v),
    "TiltPseudoInverse": lambda v: alloc.TiltPseudoInverse(v),
}


# --------------------------------------------------------------------------------------------
# Child side: calls, verdicts, result checks


class Invalid(Exception):
    """A returned result breaks a documented property."""


class Failure(Exception):
    """The property failed; `kind` groups failures (hypothesis reports each kind)."""

    def __init__(self, kind: str, message: str):
        super().__init__(f"[{kind}] {message}")
        self.kind, self.message = kind, message


_SINK: int | list | None = None  # the child's end of the verdict pipe (a list: no fork)


def _send(**message) -> None:
    line = json.dumps(message) + "\n"
    if isinstance(_SINK, int):
        os.write(_SINK, line.encode())
    elif _SINK is not None:
        _SINK.append(line)


def describe(x, limit: int = 600) -> str:
    """A repr that shows dtype, layout and flags of arrays."""
    if isinstance(x, np.ndarray):
        notes = []
        if x.ndim > 1 and not x.flags.c_contiguous:
            notes.append("F-order" if x.flags.f_contiguous else "strided")
        elif x.ndim == 1 and not x.flags.c_contiguous:
            notes.append(f"strides {x.strides}")
        if not x.flags.writeable:
            notes.append("read-only")
        try:
            values = repr(x.tolist())
        except Exception:
            values = "..."
        text = f"np.array({values}, dtype={x.dtype.str!r})"
        if x.size == 0:
            text = f"np.empty({x.shape}, dtype={x.dtype.str!r})"
        text += f" [{', '.join(notes)}]" * bool(notes)
    elif isinstance(x, memoryview):
        text = f"memoryview({x.tobytes()!r})"
    elif isinstance(x, (list, tuple)) and any(isinstance(v, np.ndarray) for v in x):
        inner = ", ".join(describe(v, limit) for v in x)
        text = f"[{inner}]" if isinstance(x, list) else f"({inner},)"
    else:
        text = repr(x)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def fmt(name: str, *args, **kwargs) -> str:
    parts = [describe(a) for a in args] + [f"{k}={describe(v)}" for k, v in kwargs.items()]
    return f"{name}({', '.join(parts)})"


class Outcome:
    def __init__(self, value, error):
        self.value, self.error = value, error

    @property
    def ok(self) -> bool:
        return self.error is None


IGNORED: set[str] = set()  # kinds reported by an earlier round: the child goes on past them


def fail(kind: str, message: str) -> None:
    """Fails the example, unless an earlier round reported this kind (then it goes on)."""
    if kind not in IGNORED:
        raise Failure(kind, message)


def call(api: str, text: str, fn, *args, **kwargs) -> Outcome:
    """Runs one API call: its result, or the AllocError it raised; anything else fails."""
    _send(at=api, call=text)
    try:
        return Outcome(fn(*args, **kwargs), None)
    except alloc.AllocError as e:
        return Outcome(None, e)
    except BaseException as e:  # a pyo3 PanicException is a BaseException
        name = f"{type(e).__module__}.{type(e).__qualname__}"
        fail(f"{api} raised {type(e).__name__}", f"{text}\n    raised {name}: {e}")
        return Outcome(None, e)  # an ignored kind: taken as a refusal


def check(api: str, text: str, validate, *args) -> bool:
    """Whether `validate(*args)` passes; a failure of an ignored kind gives False."""
    try:
        validate(*args)
        return True
    except Invalid as e:
        fail(f"{api}: invalid result", f"{text}\n    returned an invalid result: {e}")
    except Failure:
        raise
    except BaseException as e:
        fail(
            f"{api}: reading the result raised {type(e).__name__}",
            f"{text}\n    returned a result whose checks raised {type(e).__qualname__}: {e}\n"
            + traceback.format_exc(limit=-3),
        )
    return False


def expect(api: str, text: str, out: Outcome, junk: str | None, validate=None, *args):
    """The result if the call returned (checked by `validate`); a junk value must be refused."""
    if junk is not None:
        if out.ok:
            fail(
                f"{api}: accepted junk",
                f"{text}\n    returned {describe(out.value, 200)} instead of raising an "
                f"AllocError: {junk}",
            )
        return None
    if out.ok and validate is not None and not check(api, text, validate, out.value, *args):
        return None  # invalid, of a kind reported before: nothing more to check on it
    return out.value if out.ok else None


def agree(api: str, text: str, got, ref: Outcome, fields) -> None:
    """`got` must equal the result `ref` of the same command as C-contiguous float64."""
    if not ref.ok:
        fail(
            f"{api}: inconsistent",
            f"{text}\n    returned a result, but the same values as a C-contiguous float64 array "
            f"are refused: {ref.error!r}",
        )
        return
    for name in fields:
        a, b = np.asarray(getattr(got, name)), np.asarray(getattr(ref.value, name))
        if a.shape != b.shape or a.dtype != b.dtype or not np.array_equal(a, b):
            fail(
                f"{api}: inconsistent",
                f"{text}\n    returned {name} = {describe(a, 300)}, but the same values as a "
                f"C-contiguous float64 array give {describe(b, 300)}",
            )
            return


def finite_float(name: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, float):
        raise Invalid(f"{name} is {v!r}, not a float")
    if not math.isfinite(v):
        raise Invalid(f"{name} = {v!r} is not finite")
    return v


def not_nan_float(name: str, v) -> float:
    """The objective `cost` is ±inf where its value is beyond the float range (wrenches near
    1.8e308); never NaN."""
    if isinstance(v, bool) or not isinstance(v, float):
        raise Invalid(f"{name} is {v!r}, not a float")
    if math.isnan(v):
        raise Invalid(f"{name} is NaN")
    return v


def not_nan(name: str, a: np.ndarray) -> np.ndarray:
    first_bad(name, np.isnan(a), a, "is NaN")
    return a


def count(name: str, v) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 0:
        raise Invalid(f"{name} is {v!r}, not a non-negative int")
    return v


def array(
    name: str, a, shape: tuple[int, ...], dtype=np.float64, finite: bool = True
) -> np.ndarray:
    if not isinstance(a, np.ndarray):
        raise Invalid(f"{name} is a {type(a).__name__}, not an ndarray")
    if a.dtype != np.dtype(dtype):
        raise Invalid(f"{name} has dtype {a.dtype.str}, not {np.dtype(dtype).str}")
    if a.shape != shape:
        raise Invalid(f"{name} has shape {a.shape}, not {shape}")
    if a.dtype.kind == "f" and finite:
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            i = tuple(int(j) for j in bad[0])
            raise Invalid(f"{name}[{', '.join(map(str, i))}] = {a[i]!r} is not finite")
    return a


def first_bad(name: str, bad: np.ndarray, a: np.ndarray, what: str) -> None:
    where = np.argwhere(bad)
    if where.size:
        i = tuple(int(j) for j in where[0])
        raise Invalid(f"{name}[{', '.join(map(str, i))}] = {a[i]!r} {what}")


def equal(name: str, got, want) -> None:
    if isinstance(want, np.ndarray):
        if not np.array_equal(np.asarray(got), want):
            raise Invalid(f"{name} is {describe(got, 200)}, not {describe(want, 200)}")
    elif got != want:
        raise Invalid(f"{name} is {got!r}, not {want!r}")


# Hexacopter results -------------------------------------------------------------------------


def check_hexacopter(h, given: dict) -> None:
    if not isinstance(h, alloc.Hexacopter):
        raise Invalid(f"a {type(h).__name__}, not a Hexacopter")
    for name in ("mu", "kappa", "arm", "omega_min", "omega_max", "thrust_min", "thrust_max"):
        finite_float(name, getattr(h, name))
    finite_float("yaw_torque_max", h.yaw_torque_max)
    for name, v in given.items():
        equal(name, getattr(h, name), v)
    if not 0 <= h.omega_min <= h.omega_max or not 0 <= h.thrust_min <= h.thrust_max:
        raise Invalid(f"limits out of order: {h!r}, thrust [{h.thrust_min}, {h.thrust_max}]")
    array("allocation_matrix", h.allocation_matrix, (4, 6))


def default_yaw_refused(h) -> str | None:
    """Why the default yaw reserve (the paper's) leaves `h` no thrust range, if it does (the
    core's test, in the same floating-point operations)."""
    n = h.paper_yaw_reserve
    margin = h.mu / h.kappa * n
    if n >= h.yaw_torque_max or h.thrust_min + margin >= h.thrust_max - margin:
        return f"the default yaw reserve {n!r} leaves {h!r} no thrust range"
    return None


def check_wca(w, h, yaw, mode) -> None:
    if not isinstance(w, alloc.WCA):
        raise Invalid(f"a {type(w).__name__}, not a WCA")
    equal("vehicle", w.vehicle, h)
    finite_float("yaw_reserve", w.yaw_reserve)
    if yaw is not None:
        equal("yaw_reserve", w.yaw_reserve, yaw)
    equal("mode", w.mode, mode or "interpolated")
    lo, hi = finite_float("thrust_min", w.thrust_min), finite_float("thrust_max", w.thrust_max)
    if not lo <= hi:
        raise Invalid(f"thrust range [{lo}, {hi}] is empty")


def hexa_result(r, h, rows: int | None) -> None:
    """An Allocation (`rows` None) or a BatchAllocation of `rows` rows, valid for `h`."""
    if rows is None:
        if not isinstance(r, alloc.Allocation):
            raise Invalid(f"a {type(r).__name__}, not an Allocation")
        if not isinstance(r.saturated, bool):
            raise Invalid(f"saturated is {r.saturated!r}, not a bool")
        omega, omega_sq = (
            array("omega", r.omega, (6,))[None],
            array("omega_sq", r.omega_sq, (6,))[None],
        )
        achieved = array("achieved", r.achieved, (4,))[None]
        array("weights", r.weights, (3,))
    else:
        if not isinstance(r, alloc.BatchAllocation):
            raise Invalid(f"a {type(r).__name__}, not a BatchAllocation")
        if len(r) != rows:
            raise Invalid(f"len() is {len(r)}, not {rows}")
        omega, omega_sq = (
            array("omega", r.omega, (rows, 6)),
            array("omega_sq", r.omega_sq, (rows, 6)),
        )
        achieved = array("achieved", r.achieved, (rows, 4))
        array("weights", r.weights, (rows, 3))
        array("saturated", r.saturated, (rows,), np.bool_)
    lo, hi = h.omega_min, h.omega_max
    first_bad(
        "omega",
        ~((omega >= lo * (1 - RTOL_HEXA)) & (omega <= hi * (1 + RTOL_HEXA))),
        omega,
        f"is outside [omega_min, omega_max] = [{lo!r}, {hi!r}]",
    )
    a = np.asarray(h.allocation_matrix)
    with np.errstate(all="ignore"):
        sq = omega * omega
        off = ~(np.abs(omega_sq - sq) <= RTOL_HEXA * np.maximum(np.abs(omega_sq), sq) + TINY)
        first_bad("omega_sq", off, omega_sq, "is not omega**2")
        ref, scale = omega_sq @ a.T, omega_sq @ np.abs(a).T
        off = np.isfinite(scale) & ~(np.abs(achieved - ref) <= RTOL_HEXA * scale + TINY)
    first_bad("achieved", off, achieved, "is not allocation_matrix @ omega_sq")


def check_reachable(r, thrust: float) -> None:
    if not isinstance(r, alloc.Reachable):
        raise Invalid(f"a {type(r).__name__}, not a Reachable")
    equal("thrust", finite_float("thrust", r.thrust), thrust)
    finite_float("alpha", r.alpha)
    finite_float("beta", r.beta)
    for name in ("wca_l_max", "wca_m_max", "cca_l_max", "cca_m_max"):
        if finite_float(name, getattr(r, name)) < 0:
            raise Invalid(f"{name} = {getattr(r, name)!r} < 0")
    array("wca_vertices", r.wca_vertices, (6, 2))
    array("cca_vertices", r.cca_vertices, (6, 2))


HEXA_FIELDS = ("omega", "omega_sq", "achieved", "weights", "saturated")
TILT_FIELDS = ("omega", "tilt", "thrust", "achieved", "status", "cost", "iterations", "violations")


def hexa_commands(h) -> list[list[float]]:
    """Wild commands for a vehicle: zero, subnormal, huge, and its hover thrust."""
    with np.errstate(all="ignore"):
        mid = 0.5 * (h.thrust_min + h.thrust_max)
    mid = mid if math.isfinite(mid) else 1.0
    return [
        [0.0, 0.0, 0.0, 0.0],
        [5e-324, -5e-324, 5e-324, -5e-324],
        [mid, 0.0, 0.0, 0.0],
        [mid, 0.1 * mid, -0.1 * mid, 0.01 * mid],
        [1.7e308, -1.7e308, 1.7e308, -1.7e308],
        [-1.7e308, 1.7e308, -1.7e308, 1.7e308],
        [mid, 1e300, 1e-300, -1e300],
    ]


def exercise_hexa(name: str, a, h) -> None:
    """Every wild command, one by one and as one batch, must give valid results."""
    commands = hexa_commands(h)
    for v in commands:
        text = f"{name}.allocate({v!r}) on {h!r}"
        out = call(f"{name}.allocate", text, a.allocate, v)
        expect(f"{name}.allocate", text, out, None, hexa_result, h, None)
    batch = np.array(commands * 2)
    text = f"{name}.allocate_batch({describe(batch)}) on {h!r}"
    out = call(f"{name}.allocate_batch", text, a.allocate_batch, batch)
    expect(f"{name}.allocate_batch", text, out, None, hexa_result, h, len(batch))


def hexa_allocator(h, method: str):
    """`method` on `h`; a refused vehicle or allocator falls back to the paper's vehicle."""
    kwargs = {}
    if "0.3" in method:
        kwargs = {"yaw_reserve": 0.3 * h.yaw_torque_max, "mode": "edge"}
    elif "0.1" in method:
        kwargs = {"yaw_reserve": 0.1 * h.yaw_torque_max}
    cls = alloc.CCA if method == "CCA" else alloc.WCA
    name = cls.__name__
    text = fmt(name, h, **kwargs)
    out = call(name, text, cls, h, **kwargs)
    if method == "CCA":
        a = expect(name, text, out, None)
    else:
        why = None if kwargs else default_yaw_refused(h)
        a = expect(
            name, text, out, why, check_wca, h, kwargs.get("yaw_reserve"), kwargs.get("mode")
        )
    if a is None and h != _hexa():
        return hexa_allocator(_hexa(), method)
    return a, h


def build_hexa(spec):
    if spec is DUCARD_SPEC:
        return _hexa()
    text = fmt("Hexacopter", **spec)
    out = call("Hexacopter", text, lambda: alloc.Hexacopter(**spec))
    h = expect("Hexacopter", text, out, None, check_hexacopter, dict(spec))
    return h if h is not None else _hexa()


# Tilt results -------------------------------------------------------------------------------


def tilt_limits(v):
    rotors = v.rotors
    kf = np.array([r.kf for r in rotors])
    lo = np.array([r.omega_min for r in rotors])
    hi = np.array([r.omega_max for r in rotors])
    tmax = np.array([r.tilt_max for r in rotors])
    return kf, lo, hi, tmax, np.asarray(v.effectiveness_matrix)


def tilt_result(r, limits, rows: int | None) -> None:
    """A TiltAllocation (`rows` None) or a TiltBatchAllocation of `rows` rows."""
    kf, lo, hi, tmax, gamma = limits
    n = len(kf)
    if rows is None:
        if not isinstance(r, alloc.TiltAllocation):
            raise Invalid(f"a {type(r).__name__}, not a TiltAllocation")
        omega, tilt = array("omega", r.omega, (n,))[None], array("tilt", r.tilt, (n,))[None]
        thrust = array("thrust", r.thrust, (n, 2))[None]
        achieved = array("achieved", r.achieved, (6,))[None]
        if r.status not in STATUSES:
            raise Invalid(f"status {r.status!r}")
        not_nan_float("cost", r.cost)
        count("iterations", r.iterations)
        count("violations", r.violations)
    else:
        if not isinstance(r, alloc.TiltBatchAllocation):
            raise Invalid(f"a {type(r).__name__}, not a TiltBatchAllocation")
        if len(r) != rows:
            raise Invalid(f"len() is {len(r)}, not {rows}")
        omega, tilt = array("omega", r.omega, (rows, n)), array("tilt", r.tilt, (rows, n))
        thrust = array("thrust", r.thrust, (rows, n, 2))
        achieved = array("achieved", r.achieved, (rows, 6))
        status = r.status
        if (
            not isinstance(status, np.ndarray)
            or status.dtype.kind != "U"
            or status.shape != (rows,)
        ):
            raise Invalid(f"status is {describe(status, 200)}, not a str array of shape ({rows},)")
        if not np.isin(status, STATUSES).all():
            raise Invalid(f"status {sorted(set(status.tolist()) - set(STATUSES))}")
        not_nan("cost", array("cost", r.cost, (rows,), finite=False))
        array("iterations", r.iterations, (rows,), np.uint32)
        array("violations", r.violations, (rows,), np.uint32)
    bad = ~((omega >= lo * (1 - RTOL_TILT)) & (omega <= hi * (1 + RTOL_TILT)))
    first_bad("omega", bad, omega, f"is outside the rotor's [omega_min, omega_max] ({lo}, {hi})")
    bad = ~(np.abs(tilt) <= tmax * (1 + RTOL_TILT))
    first_bad("tilt", bad, tilt, f"is outside the rotor's [-tilt_max, tilt_max] ({tmax})")
    with np.errstate(all="ignore"):
        f, want = np.hypot(thrust[..., 0], thrust[..., 1]), kf * omega * omega
        bad = ~(np.abs(f - want) <= 1e-9 * np.maximum(f, want) + TINY)
        first_bad("|thrust|", bad, f, "is not kf * omega**2")
        x = thrust.reshape(len(thrust), 2 * n)
        ref, scale = x @ gamma.T, np.abs(x) @ np.abs(gamma).T
        bad = np.isfinite(scale) & ~(np.abs(achieved - ref) <= 1e-9 * scale + TINY)
    first_bad("achieved", bad, achieved, "is not effectiveness_matrix @ thrust")


def check_rotor(r, given: dict) -> None:
    if not isinstance(r, alloc.Rotor):
        raise Invalid(f"a {type(r).__name__}, not a Rotor")
    array("position", r.position, (3,))
    array("orientation", r.orientation, (3, 3))
    for name in ("kf", "kt", "omega_min", "omega_max", "tilt_max", "spin"):
        finite_float(name, getattr(r, name))
    for name, v in given.items():
        equal(name, getattr(r, name), v)


def check_tilt_vehicle(v, rotors) -> None:
    if not isinstance(v, alloc.TiltRotorVehicle):
        raise Invalid(f"a {type(v).__name__}, not a TiltRotorVehicle")
    n = count("n", v.n)
    if len(v) != n:
        raise Invalid(f"len() is {len(v)}, n is {n}")
    got = v.rotors
    if rotors is not None and list(got) != list(rotors):
        raise Invalid("rotors differ from the rotors given")
    for i, r in enumerate(got):
        check_rotor(r, {})
        if not r.omega_min <= r.omega_max or not 0 <= r.tilt_max:
            raise Invalid(f"rotors[{i}] limits out of order: {r!r}")
    array("effectiveness_matrix", v.effectiveness_matrix, (6, 2 * n))


def tilt_commands(v) -> list[list[float]]:
    kf, lo, hi, _, _ = tilt_limits(v)
    with np.errstate(all="ignore"):
        fz = float(np.sum(kf * (0.5 * (lo + hi)) ** 2))
    fz = fz if math.isfinite(fz) else 1.0
    return [
        [0.0] * 6,
        [0.0, 0.0, fz, 0.0, 0.0, 0.0],
        [0.1 * fz, -0.1 * fz, fz, 0.01 * fz, -0.01 * fz, 0.01 * fz],
        [5e-324] * 6,
        [1.7e308, -1.7e308, 1.7e308, -1.7e308, 1.7e308, -1.7e308],
        [0.0, 0.0, -fz, 1e300, 0.0, 0.0],
    ]


def exercise_tilt(name: str, a, v) -> None:
    limits = tilt_limits(v)
    commands = tilt_commands(v)
    for u in commands:
        text = f"{name}.allocate({u!r}) on {v!r}"
        out = call(f"{name}.allocate", text, a.allocate, u)
        expect(f"{name}.allocate", text, out, None, tilt_result, limits, None)
    text = f"{name}.allocate_batch({commands!r}) on {v!r}"
    out = call(f"{name}.allocate_batch", text, a.allocate_batch, commands)
    expect(f"{name}.allocate_batch", text, out, None, tilt_result, limits, len(commands))


def orientation_value(o):
    if isinstance(o, tuple) and o and o[0] == "rotation":
        return rotation(*o[1:])
    return o


def make_rotor(spec: dict):
    """Rotor(**spec) through `call`: (the Rotor or None, why the spec is junk)."""
    kwargs = {k: resolve(orientation_value(v)) for k, v in spec.items() if v is not OMIT}
    position = kwargs.pop("position")
    given, whys = {}, []
    for name in ("kf", "kt", "omega_min", "omega_max", "tilt_max", "spin"):
        given[name], why = reading(real_param, kwargs[name])
        whys.append(why)
    given["position"], why = reading(vector_reading, position, ((3,),))
    whys.append(why)
    if kwargs.get("orientation") is not None:
        given["orientation"], why = reading(vector_reading, kwargs["orientation"], ((3, 3),))
        whys.append(why)
    junk = first_junk(*whys)
    text = fmt("Rotor", position, **kwargs)
    out = call("Rotor", text, lambda: alloc.Rotor(position, **kwargs))
    return expect("Rotor", text, out, junk, check_rotor, given), junk


def build_tilt(spec):
    """A vehicle from a spec; a refused one falls back to the paper's."""
    if spec is NERY_SPEC:
        return _tilt()
    if "rotors" in spec:
        rotors = [make_rotor(r)[0] for r in spec["rotors"]]
        if any(r is None for r in rotors):
            return _tilt()
        text = f"TiltRotorVehicle({describe(rotors)})"
        out = call("TiltRotorVehicle", text, alloc.TiltRotorVehicle, rotors)
        v = expect("TiltRotorVehicle", text, out, None, check_tilt_vehicle, rotors)
    else:
        text = fmt("TiltRotorVehicle.regular", **spec)
        out = call("TiltRotorVehicle.regular", text, lambda: alloc.TiltRotorVehicle.regular(**spec))
        v = expect("TiltRotorVehicle.regular", text, out, None, check_tilt_vehicle, None)
    return v if v is not None else _tilt()


# --------------------------------------------------------------------------------------------
# The groups: bodies run in the child


def hexa_construct_body(params, wca_args, vehicles) -> None:
    params = {k: resolve(v) for k, v in params.items()}
    given, junk = {}, None
    for name, value in params.items():
        given[name], why = reading(real_param, value)
        junk = junk or why
    text = fmt("Hexacopter", **params)
    out = call("Hexacopter", text, lambda: alloc.Hexacopter(**params))
    h = expect("Hexacopter", text, out, junk, check_hexacopter, given)
    if h is not None:
        for yaw, mode in wca_args:
            kwargs = {}
            if yaw is not OMIT:
                kwargs["yaw_reserve"] = yaw.f * h.yaw_torque_max if isinstance(yaw, Frac) else yaw
            if mode is not OMIT:
                kwargs["mode"] = resolve(mode)
            kwargs = {k: resolve(v) for k, v in kwargs.items()}
            y, why_y = reading(real_param, kwargs.get("yaw_reserve"), optional=True)
            m, why_m = reading(enum_param, kwargs.get("mode"), ("interpolated", "edge"))
            text = fmt("WCA", h, **kwargs)
            out = call("WCA", text, lambda: alloc.WCA(h, **kwargs))  # noqa: B023
            why_d = default_yaw_refused(h) if y is None and why_y is None else None
            w = expect("WCA", text, out, first_junk(why_y, why_m, why_d), check_wca, h, y, m)
            if w is not None:
                exercise_hexa("WCA", w, h)
        text = fmt("CCA", h)
        c = expect("CCA", text, call("CCA", text, alloc.CCA, h), None)
        if c is not None:
            exercise_hexa("CCA", c, h)
    for vehicle in map(resolve, vehicles):
        for cls in (alloc.WCA, alloc.CCA):
            text = fmt(cls.__name__, vehicle)
            out = call(cls.__name__, text, cls, vehicle)
            expect(cls.__name__, text, out, f"{describe(vehicle, 80)} is not a Hexacopter")


def hexa_allocate_body(vehicle, singles, batches) -> None:
    v = build_hexa(vehicle)
    for method in HEXA_METHODS:
        a, h = hexa_allocator(v, method)
        name = method.split("(")[0]
        for raw, is_batch in [(x, False) for x in singles] + [(x, True) for x in batches]:
            api = f"{name}.allocate_batch" if is_batch else f"{name}.allocate"
            value = resolve(raw)
            canonical, junk = reading(command_reading, value, 4, is_batch)
            fn = a.allocate_batch if is_batch else a.allocate
            text = f"{fmt(api, value)} on {method} of {h!r}"
            rows = len(canonical) if is_batch and canonical is not None else None
            r = expect(api, text, call(api, text, fn, value), junk, hexa_result, h, rows)
            if r is not None:
                ref = call(api, f"{fmt(api, canonical)} on {h!r}", fn, canonical)
                agree(api, text, r, ref, HEXA_FIELDS)


MUTABLE = ("omega", "omega_sq", "achieved", "weights", "saturated")
RETYPES = ("int8", "uint8", "float32", "float16", "complex128", "bool", "int64", ">f8", "S8", "V8")
RESIZES = ("rows+1", "rows-1", "cols+1", "cols/8", "flat", "empty", "documented shape")
ALIASES = (None, None, None, "b.achieved", "b.achieved[:]", "np.frombuffer(b.achieved)")
ALIASES += ("np.frombuffer(b.omega_sq)[:4k]", "b.omega[:, :4]")
OUT_JUNK = (None, 0, "out", Named("WCA(ducard).allocate([30, 0, 0, 0])"))
OUT_JUNK += (Named("TiltPseudoInverse(nery).allocate_batch(np.zeros((k, 6)))"),)
OUT_JUNK += (Named("np.zeros((k, 6))"),)
OUT_JUNK += (Named("{'omega': np.zeros((k, 6)), 'saturated': np.zeros(k, bool)}"),)
OUT_JUNK += (Named("CCA(ducard).allocate_batch(np.zeros((k, 4)))"),)  # a valid out
mutations = st.tuples(
    st.sampled_from(MUTABLE),
    st.one_of(
        st.tuples(st.just("retype"), st.sampled_from(RETYPES)),
        st.tuples(st.just("retype, resize to the documented shape"), st.sampled_from(RETYPES)),
        st.tuples(st.just("resize"), st.sampled_from(RESIZES)),
        st.tuples(st.just("reshape"), st.sampled_from(("transposed", "flat"))),
        st.tuples(st.just("read-only"), st.just("")),
    ),
)


@st.composite
def out_cases(draw):
    """Commands (k, 4) and an `out=`: junk, or a previous batch mutated or aliased."""
    k = draw(st.integers(0, 10))
    commands = draw(layouts(draw(hnp.arrays(np.float64, (k, 4), elements=finite))))
    if draw(st.integers(0, 3)) == 0:
        commands = draw(command_inputs(4, batch=True))
    if draw(st.integers(0, 4)) == 0:
        return {"commands": commands, "out": draw(st.sampled_from(OUT_JUNK))}
    return {
        "commands": commands,
        "out": "batch",
        "from": draw(st.sampled_from(("WCA", "CCA"))),
        "rows": draw(st.sampled_from((0, 0, 0, -1, 1, 5))),
        "mutations": draw(st.lists(mutations, max_size=3)),
        "alias": draw(st.sampled_from(ALIASES)),
    }


def mutate(b, name: str, op: str, arg: str) -> None:
    """One change to an array of `b`, as a caller could make it (numpy may refuse it)."""
    a = getattr(b, name)
    cols = {"omega": 6, "omega_sq": 6, "achieved": 4, "weights": 3}.get(name)
    r = a.shape[0] if a.ndim else 0
    c = a.shape[1] if a.ndim > 1 else 1
    try:
        if op.startswith("retype"):
            a.dtype = np.dtype(arg)
            if op != "retype":
                a.resize((len(b), cols) if cols else (len(b),), refcheck=False)
        elif op == "read-only":
            a.flags.writeable = False
        elif op == "reshape":
            a.shape = a.shape[::-1] if arg == "transposed" else (a.size,)
        else:
            target = {
                "rows+1": (r + 1, c),
                "rows-1": (max(r - 1, 0), c),
                "cols+1": (r, c + 1),
                "cols/8": (r, max(c // 8, 1)),
                "flat": (a.size,),
                "empty": (0,),
                "documented shape": (len(b), cols) if cols else (len(b),),
            }[arg]
            a.resize(target, refcheck=False)
    except (ValueError, TypeError, AttributeError):
        pass


def alias(b, how: str, fallback):
    try:
        if how == "b.achieved":
            return b.achieved
        if how == "b.achieved[:]":
            return b.achieved[:]
        if how == "np.frombuffer(b.achieved)":
            return np.frombuffer(b.achieved, dtype=np.float64).reshape(-1, 4)
        if how == "np.frombuffer(b.omega_sq)[:4k]":
            return np.frombuffer(b.omega_sq, dtype=np.float64)[: 4 * len(b)].reshape(-1, 4)
        return b.omega[:, :4]
    except (ValueError, TypeError, AttributeError, BufferError, IndexError):
        return fallback


def snapshot(x):
    """A copy of the commands as they are before the call (which may overwrite them)."""
    if isinstance(x, np.ndarray):
        return x.copy()
    try:
        return copy.deepcopy(x)
    except Exception:
        return x


def make_out(case, k: int):
    """The `out=` of a case, with its description."""
    spec = case["out"]
    if spec != "batch":
        if not isinstance(spec, Named):
            return spec, repr(spec)
        if spec.name.startswith("WCA"):
            return alloc.WCA(_hexa()).allocate([30, 0, 0, 0]), spec.name
        if spec.name.startswith("TiltPseudoInverse"):
            return alloc.TiltPseudoInverse(_tilt()).allocate_batch(np.zeros((k, 6))), spec.name
        if spec.name.startswith("np.zeros"):
            return np.zeros((k, 6)), spec.name
        if spec.name.startswith("{"):
            return {"omega": np.zeros((k, 6)), "saturated": np.zeros(k, bool)}, spec.name
        return alloc.CCA(_hexa()).allocate_batch(np.zeros((k, 4))), spec.name
    src = alloc.WCA(_hexa()) if case["from"] == "WCA" else alloc.CCA(_hexa())
    b = src.allocate_batch(np.tile([30.0, 1.0, -1.0, 0.1], (max(k + case["rows"], 0), 1)))
    for name, (op, arg) in case["mutations"]:
        mutate(b, name, op, arg)
    text = f"{case['from']}(ducard).allocate_batch(<{len(b)} rows>)"
    if case["mutations"]:
        text += f" changed by {case['mutations']}"
    return b, text


def hexa_out_body(vehicle, cases) -> None:
    v = build_hexa(vehicle)
    for case in cases:
        for method in HEXA_METHODS:
            a, h = hexa_allocator(v, method)
            one_out(a, h, method.split("(")[0], case)


def one_out(a, h, name: str, case) -> None:
    api = f"{name}.allocate_batch(out=)"
    commands = resolve(case["commands"])
    canonical, _ = reading(command_reading, commands, 4, True)
    out, out_text = make_out(case, len(canonical) if canonical is not None else 0)
    if case.get("alias"):
        commands = alias(out, case["alias"], commands)
        out_text += f", commands = {case['alias']}"
    before = snapshot(commands)
    canonical, junk = reading(command_reading, before, 4, True)
    if out is not None and not isinstance(out, alloc.BatchAllocation):
        junk = junk or f"out = {describe(out, 80)} is not a BatchAllocation"
    text = f"{name}.allocate_batch({describe(commands)}, out={out_text}) on {h!r}"
    r = call(api, text, a.allocate_batch, commands, out=out)
    r = expect(api, text, r, junk, hexa_result, h, None if canonical is None else len(canonical))
    if r is None:
        return
    if out is not None and r is not out:
        fail(f"{api}: invalid result", f"{text}\n    returned a new object, not out")
    ref = call(api, f"{name}.allocate_batch({describe(canonical)})", a.allocate_batch, canonical)
    agree(api, text, r, ref, HEXA_FIELDS)


def reachable_body(vehicle, queries) -> None:
    junk = None
    if vehicle is DUCARD_SPEC or isinstance(vehicle, HexaSpec):
        h = build_hexa(vehicle)
        lo, hi, top = h.thrust_min, h.thrust_max, h.yaw_torque_max
    else:
        h = resolve(vehicle)
        junk = f"{describe(h, 80)} is not a Hexacopter"
        lo, hi, top = 0.0, 1.0, 1.0
    for thrust, yaw in queries:
        thrust = lo + thrust.f * (hi - lo) if isinstance(thrust, Frac) else resolve(thrust)
        kwargs = {}
        if yaw is not OMIT:
            kwargs["yaw_reserve"] = yaw.f * top if isinstance(yaw, Frac) else resolve(yaw)
        t, why_t = reading(real_param, thrust)
        if why_t is None and math.isnan(t):
            why_t = "thrust is NaN"
        y, why_y = reading(real_param, kwargs.get("yaw_reserve"), optional=True)
        if why_y is None and y is None and isinstance(h, alloc.Hexacopter):
            why_y = default_yaw_refused(h)
        text = fmt("reachable", h, thrust, **kwargs)
        out = call("reachable", text, lambda: alloc.reachable(h, thrust, **kwargs))  # noqa: B023
        expect("reachable", text, out, first_junk(junk, why_t, why_y), check_reachable, t)


def tilt_vehicle_body(rotors, container, regular) -> None:
    regular = {k: resolve(v) for k, v in regular.items()}
    built, junk = [], None
    for spec in rotors:
        r, why = make_rotor(spec)
        junk = junk or why
        if r is not None:
            built.append(r)
    vehicles = []
    if junk is None and len(built) == len(rotors):
        arg = {
            "list": built,
            "tuple": tuple(built),
            "list + [None]": [*built, None],
            "list + [Hexacopter]": [*built, _hexa()],
            "first rotor": built[0] if built else None,
            "empty list": [],
            "list * 2": built * 2,
        }[container]
        bad = None
        if not isinstance(arg, (list, tuple)) or not all(isinstance(r, alloc.Rotor) for r in arg):
            bad = f"{describe(arg, 80)} is not a list of Rotors"
        text = f"TiltRotorVehicle({describe(arg, 300)})"
        out = call("TiltRotorVehicle", text, alloc.TiltRotorVehicle, arg)
        v = expect("TiltRotorVehicle", text, out, bad, check_tilt_vehicle, arg)
        if v is not None:
            vehicles.append(v)
    readings = [reading(count_param, regular["n"])]
    readings += [reading(real_param, regular[k]) for k in regular if k != "n"]
    text = fmt("TiltRotorVehicle.regular", **regular)
    out = call("TiltRotorVehicle.regular", text, lambda: alloc.TiltRotorVehicle.regular(**regular))
    junk = first_junk(*(why for _, why in readings))
    v = expect("TiltRotorVehicle.regular", text, out, junk, check_tilt_vehicle, None)
    if v is not None:
        vehicles.append(v)
    for v in vehicles:
        for name in ("TiltPseudoInverse", "TiltAllocator"):
            text = f"{name}({v!r})"
            a = expect(name, text, call(name, text, TILT_METHODS[name], v), None)
            if a is not None:
                exercise_tilt(name, a, v)


SETTING_VALUES = {
    "rotor_weights": st.one_of(
        st.just(None),
        st.lists(st.floats(0.0, 10.0), min_size=6, max_size=6),
        st.lists(st.one_of(finite, st.sampled_from(NON_FINITE)), max_size=8),
        command_inputs(6, batch=False),
        st.sampled_from(JUNK_OBJECTS),
    ),
    "smoothing": st.one_of(st.floats(0.0, 10.0), param_values),
    "wrench_weights": st.one_of(
        st.just(None),
        st.lists(st.floats(0.0, 1e3), min_size=6, max_size=6),
        command_inputs(6, batch=False),
        st.sampled_from(JUNK_OBJECTS),
    ),
    "regularization": st.one_of(st.floats(1e-12, 1.0), param_values),
    "max_iter": count_values,
    "tolerance": st.one_of(st.floats(1e-12, 1e-3), param_values),
    "time_limit": st.one_of(st.just(None), st.floats(1e-4, 1.0), param_values),
    "shortcut": st.one_of(st.booleans(), st.sampled_from((0, 1, 2, None, "no", np.bool_(False)))),
    "refinement": st.one_of(st.booleans(), st.sampled_from((0, 1, None, "yes", [], 1.0))),
    "active_set": st.one_of(st.booleans(), st.sampled_from((0, 1, None, "yes", [], 1.0))),
}
thrust_set_values = st.one_of(
    st.just(OMIT),
    st.sampled_from(("soc", "polytope", "SOC", "cone", "", b"soc", np.str_("polytope"), None, 0)),
    st.sampled_from(JUNK_OBJECTS),
)
facet_values = st.one_of(st.just(OMIT), st.integers(0, 64), count_values)


def check_tilt_allocator(a, v) -> None:
    equal("vehicle.n", a.vehicle.n, v.n)
    if a.thrust_set not in ("soc", "polytope"):
        raise Invalid(f"thrust_set is {a.thrust_set!r}")


def tilt_settings_body(vehicle, thrust_set, facets, settings_) -> None:
    if vehicle is NERY_SPEC or isinstance(vehicle, TiltSpec):
        v, bad_vehicle = build_tilt(vehicle), None
    else:
        v = resolve(vehicle)
        bad_vehicle = f"{describe(v, 80)} is not a TiltRotorVehicle"
    n = v.n if bad_vehicle is None else 6
    kwargs = {k: resolve(w) for k, w in settings_.items()}
    if thrust_set is not OMIT:
        kwargs["thrust_set"] = resolve(thrust_set)
    if facets is not OMIT:
        kwargs["facets"] = resolve(facets)
    # None is the default for every setting (the signature says Optional); flags take anything
    rules = {
        "thrust_set": lambda x: enum_param(x, ("soc", "polytope"), optional=True),
        "facets": lambda x: None if x is None else count_param(x),
        "max_iter": lambda x: None if x is None else count_param(x),
        "rotor_weights": lambda x: vector_reading(x, ((n,), (0,)), optional=True),
        "wrench_weights": lambda x: vector_reading(x, ((6,),), optional=True),
        "smoothing": lambda x: real_param(x, optional=True),
        "regularization": lambda x: real_param(x, optional=True),
        "tolerance": lambda x: real_param(x, optional=True),
        "time_limit": lambda x: real_param(x, optional=True),
    }
    whys = [bad_vehicle] + [reading(rules[k], x)[1] for k, x in kwargs.items() if k in rules]
    # Facets apply to the polytope only: with the cone (the default) they are refused.
    thrust_set_ = kwargs.get("thrust_set")
    polytope = isinstance(thrust_set_, str) and thrust_set_ == "polytope"
    if kwargs.get("facets") is not None and not polytope:
        whys.append(f"facets = {kwargs['facets']!r} without thrust_set='polytope'")
    for cls in (alloc.TiltAllocator, alloc.TiltRelaxed):
        name = cls.__name__
        text = fmt(name, v, **kwargs)
        out = call(name, text, lambda: cls(v, **kwargs))  # noqa: B023
        a = expect(name, text, out, first_junk(*whys), check_tilt_allocator, v)
        if a is not None:
            exercise_tilt(name, a, v)
    text = fmt("TiltPseudoInverse", v)
    out = call("TiltPseudoInverse", text, alloc.TiltPseudoInverse, v)
    p = expect("TiltPseudoInverse", text, out, bad_vehicle)
    if p is not None:
        exercise_tilt("TiltPseudoInverse", p, v)


def tilt_allocate_body(vehicle, calls) -> None:
    vehicle = build_tilt(vehicle)
    for method, make in TILT_METHODS.items():
        v, name = vehicle, method.split("(")[0]
        text = f"{method} on {v!r}"
        a = expect(name, text, call(name, text, make, v), None)
        if a is None:
            v = _tilt()
            a = make(v)
        tilt_sequence(a, v, make, method, name, calls)


def tilt_sequence(a, v, make, method: str, name: str, calls) -> None:
    """The calls in order on `a`; each result equals a fresh twin's replaying the calls `a`
    accepted before it (a refused call must leave the allocator's state as it was)."""
    limits = tilt_limits(v)
    accepted = []  # what `a` returned on, junk too (of an ignored kind): its state
    for is_batch, raw in calls:
        value = resolve(raw)
        api = f"{name}.allocate_batch" if is_batch else f"{name}.allocate"
        canonical, junk = reading(command_reading, value, 6, is_batch)
        text = f"{fmt(api, value)} on {method} of {v!r} after {len(accepted)} accepted calls"
        fn = a.allocate_batch if is_batch else a.allocate
        rows = len(canonical) if is_batch and canonical is not None else None
        out = call(api, text, fn, value)
        r = expect(api, text, out, junk, tilt_result, limits, rows)
        if r is not None:
            twin = make(v)
            for b, u in accepted:
                try:
                    (twin.allocate_batch if b else twin.allocate)(u)
                except BaseException:
                    pass  # `a` returned on it: reported already if it should not have
            twin_fn = twin.allocate_batch if is_batch else twin.allocate
            agree(api, text, r, call(api, fmt(api, canonical), twin_fn, canonical), TILT_FIELDS)
        if out.ok:
            accepted.append((is_batch, value))


# --------------------------------------------------------------------------------------------
# Parent side: one forked child per example


class JunkFailure(AssertionError):
    """A property failure, re-raised in the worker; one subclass per kind of failure."""

    kind = ""


_KINDS: dict[str, type[JunkFailure]] = {}


def failure(kind: str, message: str) -> JunkFailure:
    cls = _KINDS.get(kind)
    if cls is None:
        cls = _KINDS[kind] = type("JunkFailure", (JunkFailure,), {"kind": kind})
    return cls(f"[{kind}] {message}")


_ERR = tempfile.TemporaryFile()  # the child's stdout and stderr


def _limit_child() -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    try:
        with open("/proc/self/statm") as f:
            size = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        limit = size + (4 << 30)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (OSError, ValueError):
        pass


def _child_output() -> str:
    os.lseek(_ERR.fileno(), 0, os.SEEK_SET)
    text = os.read(_ERR.fileno(), 1 << 16).decode(errors="replace")
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return "\n".join(f"    | {ln[:300]}" for ln in lines[:8])


def _run_body(body, args) -> None:
    verdict = {"ok": True}
    try:
        body(*args)
    except Failure as f:
        verdict = {"fail": f.kind, "message": f.message}
    except BaseException:
        verdict = {"fail": "test error", "message": traceback.format_exc()}
    _send(**verdict)


STATS = {"examples": 0, "killed": 0}
HANGS: list[str] = []  # hangs found: each ended its example, the run went on
HUNG: set[str] = set()  # the calls that hung


def _wait(pid: int, r: int) -> tuple[list[str], int | None]:
    """The child's messages and wait status; None for a hang (the child is killed)."""
    data, api, text = b"", "?", ""
    started = time.monotonic()  # of the current call
    while True:
        elapsed = time.monotonic() - started
        limit = KNOWN_HANG_SECONDS if f"{api}: hang" in IGNORED else HANG_SECONDS
        if text in HUNG or elapsed > limit:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            os.close(r)
            STATS["killed"] += 1
            if text:
                HUNG.add(text)
            if f"{api}: hang" not in IGNORED:
                IGNORED.add(f"{api}: hang")
                where = text or "<before the first call>"
                HANGS.append(f"[{api}: hang] {where}\n    did not return within {HANG_SECONDS:g} s")
            return [], None
        if select.select([r], [], [], max(limit - elapsed, 0.0))[0]:
            chunk = os.read(r, 1 << 16)
            if not chunk:
                break
            data += chunk
            for line in reversed(data.split(b"\n")[:-1][-4:]):  # the last complete messages
                message = json.loads(line)
                if "at" in message:
                    if message["call"] != text:
                        api, text, started = message["at"], message["call"], time.monotonic()
                    break
    os.close(r)
    STATS["examples"] += 1
    return data.decode().splitlines(), os.waitpid(pid, 0)[1]


def isolated(body, *args) -> None:
    """Runs `body(*args)` in a forked child; its failure or crash is raised here, a hang is
    recorded in HANGS (not shrunk: each try would hang again)."""
    global _SINK
    if not hasattr(os, "fork"):  # no isolation: a crash ends the worker, test_junk names it
        _SINK = []
        _run_body(body, args)
        messages, status, _SINK = _SINK, 0, None
    else:
        os.lseek(_ERR.fileno(), 0, os.SEEK_SET)
        os.ftruncate(_ERR.fileno(), 0)
        sys.stdout.flush()
        sys.stderr.flush()
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child
            try:
                gc.disable()  # a collection would touch, so copy, every page of the parent
                os.close(r)
                os.dup2(_ERR.fileno(), 1)
                os.dup2(_ERR.fileno(), 2)
                _limit_child()
                _SINK = w
                _run_body(body, args)
            finally:
                os._exit(0)
        os.close(w)
        messages, status = _wait(pid, r)
        if status is None:
            return
    parsed = [json.loads(m) for m in messages]
    verdict = next((m for m in parsed if "ok" in m or "fail" in m), None)
    if verdict is not None and "ok" in verdict:
        return
    if verdict is not None:
        raise failure(verdict["fail"], verdict["message"])
    at = [m for m in parsed if "at" in m]
    api, where = (at[-1]["at"], at[-1]["call"]) if at else ("?", "<before the first call>")
    before = "".join(f"\n      {m['call'][:300]}" for m in at[-4:-1])
    if before:  # memory corrupted by an earlier call may bring the process down later
        before = f"\n    after the calls (the last {len(at[-4:-1])}):{before}"
    if os.WIFSIGNALED(status):
        how = signal.Signals(os.WTERMSIG(status)).name
    else:
        how = f"exit status {os.WEXITSTATUS(status)}"
    kind = f"{api}: crashed ({how})"
    if kind not in IGNORED:  # else an earlier round reported it: the example counts as passed
        raise failure(kind, f"{where}\n    killed the process: {how}{before}\n{_child_output()}")


# --------------------------------------------------------------------------------------------
# The hypothesis properties, one per group

GROUPS: dict = {}  # name -> the property, run by `run`
EXAMPLES_SCALE = float(os.environ.get("JUNK_EXAMPLES_SCALE", "1"))  # > 1 to explore longer


def examples(name: str, cases: list[dict]):
    """Explicit examples (run first, every round): inputs known to have broken the API."""

    def decorate(test):
        for case in reversed(cases):
            test = example(**case)(test)
        return test

    return decorate


def group(examples: int):
    def register(test):
        n = max(1, round(examples * EXAMPLES_SCALE))
        GROUPS[test.__name__] = settings(SETTINGS, max_examples=n)(test)
        return test

    return register


@group(250)
@given(
    params=tweaked(DUCARD, dict.fromkeys(DUCARD, param_values), most=5),
    wca_args=st.lists(st.tuples(yaw_values, mode_values), min_size=1, max_size=3),
    vehicles=st.lists(st.sampled_from(HEXA_JUNK), max_size=2),
)
def hexa_construct(params, wca_args, vehicles):
    isolated(hexa_construct_body, params, wca_args, vehicles)


@group(200)
@examples(
    "hexa_allocate",
    [
        {
            "vehicle": DUCARD_SPEC,
            "singles": [b"\x01\x02\x03\x04"],
            "batches": [[[b"1", b"2", b"3", b"4"]]],
        }
    ],
)
@given(
    vehicle=hexa_specs,
    singles=st.lists(command_inputs(4, batch=False), min_size=1, max_size=2),
    batches=st.lists(command_inputs(4, batch=True), min_size=1, max_size=2),
)
def hexa_allocate(vehicle, singles, batches):
    isolated(hexa_allocate_body, vehicle, singles, batches)


@group(200)
@examples(
    "hexa_out",
    [
        {
            "vehicle": DUCARD_SPEC,
            "cases": [
                {
                    "commands": np.tile([30.0, 1.0, -1.0, 0.1], (8, 1)),
                    "out": "batch",
                    "from": "WCA",
                    "rows": 0,
                    "mutations": [(name, (op, "int8"))],
                    "alias": None,
                }
            ],
        }
        for name in ("omega", "achieved")
        for op in ("retype", "retype, resize to the documented shape")
    ],
)
@given(vehicle=hexa_specs, cases=st.lists(out_cases(), min_size=1, max_size=2))
def hexa_out(vehicle, cases):
    isolated(hexa_out_body, vehicle, cases)


@group(250)
@given(
    vehicle=st.one_of(hexa_specs, hexa_specs, st.sampled_from(HEXA_JUNK)),
    queries=st.lists(
        st.tuples(
            st.one_of(
                st.floats(-0.2, 1.2).map(Frac),
                finite,
                st.sampled_from(NON_FINITE + ODD_NUMBERS + JUNK_OBJECTS),
            ),
            yaw_values,
        ),
        min_size=1,
        max_size=3,
    ),
)
def reachable(vehicle, queries):
    isolated(reachable_body, vehicle, queries)


@group(200)
@examples(
    "tilt_vehicle",
    [
        {"rotors": [], "container": "list", "regular": {**NERY, **change}}
        for change in [{"n": n} for n in (0, 1, 2, 3, 2**62, 10**12, -1, 8.0, True)]
        + [{"kt": 1e308}, {"arm": 1e155}]
    ],
)
@given(
    rotors=st.lists(rotor_specs(junk=True), min_size=0, max_size=7),
    container=st.sampled_from(
        ("list",) * 4
        + ("tuple", "list + [None]", "list + [Hexacopter]", "first rotor", "empty list", "list * 2")
    ),
    regular=tweaked(
        NERY,
        {
            "n": st.one_of(
                st.sampled_from((0, 1, 2, 3, 2**62, 10**12, -1, 8.0, True)), count_values
            ),
            **dict.fromkeys(
                ("arm", "kf", "kt", "omega_min", "omega_max", "tilt_max"), param_values
            ),
        },
        most=7,
    ),
)
def tilt_vehicle(rotors, container, regular):
    isolated(tilt_vehicle_body, rotors, container, regular)


@group(200)
@given(
    vehicle=st.one_of(st.just(NERY_SPEC), tilt_specs, st.sampled_from(TILT_JUNK)),
    thrust_set=thrust_set_values,
    facets=facet_values,
    settings_=tweaked({}, SETTING_VALUES, most=4),
)
def tilt_settings(vehicle, thrust_set, facets, settings_):
    isolated(tilt_settings_body, vehicle, thrust_set, facets, settings_)


@group(200)
@given(
    vehicle=tilt_specs,
    calls=st.lists(
        st.booleans().flatmap(lambda b: st.tuples(st.just(b), command_inputs(6, batch=b, rows=4))),
        min_size=1,
        max_size=3,
    ),
)
def tilt_allocate(vehicle, calls):
    isolated(tilt_allocate_body, vehicle, calls)


# --------------------------------------------------------------------------------------------


def _leaves(e: BaseException):
    if isinstance(getattr(e, "exceptions", None), (list, tuple)):  # an exception group
        for sub in e.exceptions:
            yield from _leaves(sub)
    else:
        yield e


MAX_ROUNDS = int(os.environ.get("JUNK_MAX_ROUNDS", "8"))
BUDGET = float(os.environ.get("JUNK_GROUP_BUDGET", "12"))  # s: no new round starts after it


def report(leaf: BaseException) -> str:
    text = (
        str(leaf)
        if isinstance(leaf, JunkFailure)
        else "".join(traceback.format_exception(type(leaf), leaf, leaf.__traceback__))
    )
    return "\n".join([text, *getattr(leaf, "__notes__", [])])


def _round(name: str, i: int, began: float, verdict: str) -> None:
    print(
        f"{name}: round {i + 1} {verdict} in {time.perf_counter() - began:.1f} s: "
        f"{STATS['examples']} examples, {STATS['killed']} cut off as hangs"
    )
    STATS.update(examples=0, killed=0)


def run(name: str) -> int:
    """Runs the group's property in rounds: hypothesis stops exploring soon after a bug, so
    each round ignores the kinds of failure reported before and looks for new ones."""
    start, reports, note = time.perf_counter(), [], ""
    for i in range(MAX_ROUNDS):
        began = time.perf_counter()
        if reports and began - start > BUDGET:
            note = f"stopped after {i} rounds ({BUDGET:g} s): there may be more kinds of failure"
            break
        try:
            GROUPS[name]()
            _round(name, i, began, "passed")
            break
        except BaseException as e:
            leaves, kinds = [], set()
            for leaf in _leaves(e):  # one report per kind (a flaky failure repeats it)
                kind = getattr(leaf, "kind", None)
                if kind is None or kind not in kinds:
                    leaves.append(leaf)
                    kinds.add(kind)
            reports += [report(leaf) for leaf in leaves]
            kinds.discard(None)
            _round(name, i, began, "failed")
            if not kinds - IGNORED:
                break
            IGNORED.update(kinds)
    else:
        note = f"stopped after {MAX_ROUNDS} rounds: there may be more kinds of failure"
    reports += HANGS
    elapsed = time.perf_counter() - start
    if not reports:
        print(f"{name}: passed in {elapsed:.1f} s")
        return 0
    print(f"{name}: {len(reports)} kind(s) of failure ({len(HANGS)} hangs) in {elapsed:.1f} s")
    for i, text in enumerate(reports, 1):
        print(f"\n--- failure {i}: {text}")
    if note:
        print(f"\n({note})")
    return 1


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[1] not in GROUPS:
        print(f"usage: {argv[0]} {{{','.join(GROUPS)}}}", file=sys.stderr)
        return 2
    expected = os.environ.get("JUNK_ALLOC_DIR")
    here = os.path.dirname(os.path.realpath(alloc.__file__))
    if expected and here != os.path.realpath(expected):
        print(f"imported alloc from {here}, expected {expected}", file=sys.stderr)
        return 2
    warnings.simplefilter("ignore")
    os.environ["RUST_BACKTRACE"] = "0"
    return run(argv[1])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
