"""ERA identification of a window's free response, stabilised toward the approach physics.

At constant closing speed the inverse size y = f/S' is a straight line in time: the free
response of a double integrator, a double pole at z = 1. ERA on a noisy window moves that pole
inside the unit circle, and the forecast then decays instead of reaching y = 0 (contact). The
stabilisation here keeps ERA's identification but constrains its poles:

1. ERA (``control.eigensys_realization``) on the window, order r chosen from the Hankel
   singular values: those above ``sv_factor`` x their median (the noise floor), at least 2 and
   at most ``max_order``;
2. poles within ``snap`` of 1 are set to exactly 1 and form one Jordan chain (a polynomial
   trend); at least two poles are kept there, the constant-velocity structure; other real poles
   inside the unit circle stay (decaying transients); the rest (diverging, oscillating) are
   dropped as unphysical for an approach;
3. with these poles fixed, the output map and initial state are refitted to the window by least
   squares, so the model reproduces the data it was identified on.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

__all__ = ["StabilisedModel", "identify"]


@dataclass(frozen=True)
class StabilisedModel:
    """x[k+1] = A x[k], y[k] = C x[k]; ``x_last`` is the state at the window's last sample."""

    A: NDArray[np.float64]
    C: NDArray[np.float64]
    x_last: NDArray[np.float64]
    order: int
    era_poles: NDArray[np.complex128]
    n_chain: int = 2
    others: tuple[float, ...] = ()
    #: covariance of ``x_last`` from the least-squares refit (residual variance x (B^T B)^-1)
    x_cov: NDArray[np.float64] | None = None
    #: the refit's residual variance (the measurement noise it implies)
    resid_var: float = float("nan")

    def predict_next(self) -> tuple[float, float]:
        """The next frame's y and its variance (state uncertainty plus the residual noise)."""
        x = self.A @ self.x_last
        y = float(self.C @ x)
        if self.x_cov is None:
            return y, float("nan")
        ca = self.C @ self.A
        return y, float(ca @ self.x_cov @ ca) + self.resid_var

    def advanced(self) -> StabilisedModel:
        """The same model one frame later (no new data)."""
        cov = None if self.x_cov is None else self.A @ self.x_cov @ self.A.T
        return replace(self, x_last=self.A @ self.x_last, x_cov=cov)

    def path(self, steps: int) -> NDArray[np.float64]:
        """Y for the next ``steps`` frames, C A^j x_last for j = 1..steps (closed form)."""
        t = np.arange(1, steps + 1, dtype=float)
        return np.asarray(_basis(t, self.n_chain, list(self.others)) @ self.x_last, float)


def _order(sv: NDArray[np.float64], factor: float, max_order: int) -> int:
    tail = sv[1:] if len(sv) > 1 else sv
    floor = float(np.median(tail)) if len(tail) else 0.0
    r = int(np.sum(sv > factor * floor)) if floor > 0 else len(sv)
    return int(min(max(r, 2), max_order))


def _structure(poles: NDArray[np.complex128], snap: float) -> tuple[int, list[float]]:
    near = [p for p in poles if abs(p - 1.0) < snap]
    others = [float(p.real) for p in poles
              if abs(p - 1.0) >= snap and abs(p.imag) < 1e-9 and abs(p.real) < 1.0]
    return max(len(near), 2), others


def _system(n_chain: int, others: list[float]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    n = n_chain + len(others)
    a = np.zeros((n, n))
    a[:n_chain, :n_chain] = np.eye(n_chain) + np.eye(n_chain, k=1)
    for i, p in enumerate(others):
        a[n_chain + i, n_chain + i] = p
    c = np.zeros(n)
    c[0] = 1.0
    c[n_chain:] = 1.0
    return a, c


def _binomial(t: NDArray[np.float64], i: int) -> NDArray[np.float64]:
    out = np.ones_like(t)
    for j in range(i):
        out = out * (t - j) / (j + 1)
    return out


def _basis(t: NDArray[np.float64], n_chain: int, others: list[float]) -> NDArray[np.float64]:
    """Rows C A^t for the Jordan chain at 1 (binomials of t) and the decaying poles."""
    cols = [_binomial(t, i) for i in range(n_chain)] + [np.power(p, t) for p in others]
    return np.stack(cols, axis=1)


def identify(y: NDArray[np.float64], *, max_order: int, sv_factor: float,
             snap: float) -> StabilisedModel:
    """Identify and stabilise a model of the free response ``y`` (see the module docstring)."""
    import control

    w = len(y)
    m = (w - 1) // 2
    n = w - 1 - m
    r_max = min(max_order, m, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        sys, sv = control.eigensys_realization(y, r=r_max, m=m, n=n)
        sv = np.asarray(sv, float)
        rank = int(np.sum(sv > 1e-12 * sv[0])) if sv.size and sv[0] > 0 else 0
        r = min(_order(sv, sv_factor, r_max), rank)
        if 0 < r < r_max:
            sys, _ = control.eigensys_realization(y, r=r, m=m, n=n)
    a_era = np.asarray(sys.A, float)[:r, :r]
    # a window without enough structure for ERA (constant data) falls back to the
    # constant-velocity structure, which the least-squares refit below handles
    poles = (np.linalg.eigvals(a_era) if r > 0 and np.all(np.isfinite(a_era))
             else np.array([1.0, 1.0], complex))
    n_chain, others = _structure(poles, snap)
    a, c = _system(n_chain, others)
    t = np.arange(w, dtype=float)
    basis = _basis(t, n_chain, others)
    x0, *_ = np.linalg.lstsq(basis, y, rcond=None)
    to_last = np.linalg.matrix_power(a, w - 1)
    cov, var = _state_cov(basis, y, np.asarray(x0, float), to_last)
    return StabilisedModel(a, c, to_last @ x0, r, poles, n_chain, tuple(others), cov, var)


def _state_cov(basis: NDArray[np.float64], y: NDArray[np.float64], x0: NDArray[np.float64],
               to_last: NDArray[np.float64]) -> tuple[NDArray[np.float64] | None, float]:
    """Covariance of the refitted state at the window's end, s^2 (B^T B)^-1 moved on, and s^2."""
    dof = len(y) - basis.shape[1]
    if dof <= 0:
        return None, float("nan")
    resid = y - basis @ x0
    var = float(resid @ resid) / dof
    try:
        inv = np.linalg.inv(basis.T @ basis)
    except np.linalg.LinAlgError:
        return None, var
    return np.asarray(to_last @ (var * inv) @ to_last.T, float), var
