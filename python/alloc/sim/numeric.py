"""The arithmetic the flight laws are written in, for one run (plain floats and `math`,
cheap at 1 kHz in Python) or for k runs in lockstep (each quantity an array of shape (k,),
NumPy): the laws are written once, component by component, against one of these two.

Only elementwise operations are used, so a run's numbers do not depend on which or how
many other runs share its arrays.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np


class Scalar:
    """One run: floats."""

    sqrt = staticmethod(math.sqrt)
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    tan = staticmethod(math.tan)
    atan2 = staticmethod(math.atan2)
    hypot = staticmethod(math.hypot)

    @staticmethod
    def asin_clipped(x: float) -> float:
        return math.asin(max(-1.0, min(1.0, x)))

    @staticmethod
    def where(condition: Any, a: Any, b: Any) -> Any:
        return a if condition else b

    @staticmethod
    def positive_part(x: float) -> float:
        return max(0.0, x)

    @staticmethod
    def nonzero(x: float) -> float:
        """`x`, or 1 where it is 0 (a divisor whose quotient is then not used)."""
        return x or 1.0

    @staticmethod
    def all(condition: Any) -> bool:
        return bool(condition)

    minimum = staticmethod(min)

    @staticmethod
    def sign(negative: bool) -> float:
        return -1.0 if negative else 1.0

    @staticmethod
    def state(d: list[float]) -> list[float]:
        """A derivative in the form `axpy` takes (an array (n, k) in lockstep)."""
        return d

    @staticmethod
    def axpy(s: list[float], h: float, k: list[float]) -> list[float]:
        """`s + h k`, component by component."""
        return [a + h * b for a, b in zip(s, k)]

    @staticmethod
    def lanes(x: Any) -> Any:
        """The rotors one by one (in lockstep: all of them as one block)."""
        return x

    @staticmethod
    def matrix(a: np.ndarray) -> Any:
        return a.tolist()

    @staticmethod
    def ones(n: int) -> list[Any]:
        return [1.0] * n

    @staticmethod
    def constants(values: tuple[float, ...]) -> tuple[Any, ...]:
        """Constants of the laws, as the operations take them fastest."""
        return values

    @staticmethod
    def matvec(matrix: list[list[float]], x: list[float]) -> list[float]:
        return [sum(map(operator.mul, row, x)) for row in matrix]

    @staticmethod
    def norm(v: Any) -> float:
        """The Euclidean norm of the components `v` (summed in order)."""
        return math.sqrt(sum([x * x for x in v]))  # 0 + x₀² is x₀²: the same order

    @staticmethod
    def divide_rows(s: list[float], start: int, stop: int, d: float) -> None:
        """`s[start:stop] /= d`, in place."""
        for i in range(start, stop):
            s[i] = s[i] / d


def _on_floats(scalar: Any, array: Any) -> Any:
    """`array`, but `scalar` on plain floats, so that a value shared by every variant is
    computed as in a single run."""

    def f(*args: Any) -> Any:
        if all(isinstance(a, float) for a in args):
            return scalar(*args)
        return array(*args)

    return staticmethod(f)


class Array:
    """k runs in lockstep: arrays of shape (k,), or a state of shape (n, k)."""

    sqrt = staticmethod(np.sqrt)
    sin = _on_floats(math.sin, np.sin)
    cos = _on_floats(math.cos, np.cos)
    tan = _on_floats(math.tan, np.tan)
    atan2 = staticmethod(np.arctan2)
    hypot = staticmethod(np.hypot)
    where = staticmethod(np.where)

    @staticmethod
    def asin_clipped(x: np.ndarray) -> np.ndarray:
        return np.arcsin(np.clip(x, -1.0, 1.0))

    @staticmethod
    def positive_part(x: np.ndarray) -> np.ndarray:
        return np.maximum(0.0, x)

    @staticmethod
    def nonzero(x: np.ndarray) -> np.ndarray:
        return x + (x == 0)  # cheaper than np.where, and exact

    @staticmethod
    def all(condition: Any) -> bool:
        return bool(condition.all()) if isinstance(condition, np.ndarray) else bool(condition)

    @staticmethod
    def minimum(a: Any, b: Any) -> Any:
        return np.minimum(a, b)

    @staticmethod
    def sign(negative: Any) -> Any:
        """−1 where `negative`, else 1."""
        return 1.0 - 2.0 * negative

    @staticmethod
    def state(d: list[Any]) -> np.ndarray:
        # The plant's derivative: rows (k,), then the rotors as one block (m, k).
        if len(d) > 1 and d[-1].ndim == 2:
            # Row by row into one buffer: cheaper than `np.array` of the rows, then a copy.
            n = len(d) - 1
            out = np.empty((n + d[-1].shape[0], d[-1].shape[1]))
            for i, row in enumerate(d[:-1]):
                out[i] = row
            out[n:] = d[-1]
            return out
        return _stacked(d)

    @staticmethod
    def axpy(s: Any, h: float, k: Any) -> np.ndarray:
        return _stacked(s) + h * _stacked(k)

    @staticmethod
    def lanes(x: Any) -> list[np.ndarray]:
        if isinstance(x, np.ndarray):
            return [x]
        if all(isinstance(v, float) for v in x):
            return [np.array(x)[:, None]]
        return [_stacked([np.broadcast_to(v, _width(x)) for v in x])]

    @staticmethod
    def matrix(a: np.ndarray) -> np.ndarray:
        return np.asarray(a, dtype=float)[:, :, None]

    @staticmethod
    def ones(n: int) -> list[Any]:
        return [1.0] * n

    @staticmethod
    def constants(values: tuple[float, ...]) -> tuple[Any, ...]:
        # 0-d arrays: NumPy combines an array with one faster than with a Python float.
        return tuple(np.array(v) for v in values)

    @staticmethod
    def norm(v: Any) -> np.ndarray:
        # Per column, the squares summed row after row, as `Scalar.norm` does.
        p = _stacked(v) if isinstance(v, list) else v
        p = p * p
        total = p[0]
        for x in p[1:]:
            total = total + x
        return np.sqrt(total)

    @staticmethod
    def divide_rows(s: np.ndarray, start: int, stop: int, d: np.ndarray) -> None:
        s[start:stop] /= d

    @staticmethod
    def matvec(matrix: np.ndarray, x: Any) -> np.ndarray:
        # Summed over the rotors in order, like `Scalar.matvec` (a reduction over a
        # non-contiguous axis of 6 is sequential), not by BLAS.
        return np.add.reduce(matrix * _stacked(x)[None, :, :], axis=1)


def _width(rows: list[Any]) -> tuple[int]:
    return (max(np.size(v) for v in rows),)


def _stacked(x: Any) -> np.ndarray:
    """A state (n, k) from its rows (k,) and blocks (m, k)."""
    if isinstance(x, np.ndarray):
        return x
    if len(x) == 1:
        return np.asarray(x[0])
    pieces, rows = [], []
    for v in x:
        if v.ndim == 1:
            rows.append(v)
            continue
        if rows:
            pieces.append(np.array(rows))
            rows = []
        pieces.append(v)
    if rows:
        pieces.append(np.array(rows))
    return pieces[0] if len(pieces) == 1 else np.concatenate(pieces)


SCALAR = Scalar()
ARRAY = Array()
