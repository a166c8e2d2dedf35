"""Experts: linear actor-critics, each with an evolved linear reinforcer (reference).

Every network is linear on the 37 inputs x (36 colour fractions and the bias):
    reinforcer   r^e = tanh(g_e . x)               in [-1, 1]; weights evolved, never learned
                 (life.reinforcer_credit distance, RECON: times the last step's speed share)
    critic       v^e = w_e . x                      linear state value
    actor        y^e = sigmoid(W_e x)               2 outputs: (translation, rotation)
    command      a   = clip(y^e + sd * z, 0, 1)     z ~ N(0, I): Gaussian exploration
    TD error     TD^e_t = r^e_t + gamma v^e(x_t) - v^e(x_{t-1})               (eq. 1)
    critic       w_e <- w_e + lr_c TD^e_t x_{t-1}                             (TD(0))
    actor        W_e <- W_e + lr_a TD^e_t ((a - y) * y * (1 - y)) x_{t-1}^T
                 the outputs move towards the executed (noisy) command when TD^e > 0 and
                 away from it when TD^e < 0, in proportion to |TD^e| (the delta rule on a
                 sigmoid unit; keeping the y(1 - y) factor is RECON).
Both values in eq. 1 use the critic's current weights.  The same equations serve the
flat learner baseline, whose reward is the extrinsic one. exp and tanh are the project's
own (elementary.py) and every sum runs in one order (ordered.py): the same bits as the
kernel, on every machine.
"""

from __future__ import annotations

import numpy as np

from tdcbim import elementary as el
from tdcbim.model.ordered import dot, matvec


def sigmoid(z: np.ndarray) -> np.ndarray:
    """1 / (1 + exp(-z)), element by element."""
    return np.array([el.sigmoid(v) for v in np.asarray(z, dtype=float).tolist()])


def reinforcer_reward(g: np.ndarray, x: np.ndarray) -> float:
    """The reinforcer's reward for the state x: tanh of a linear unit, in [-1, 1]."""
    return el.tanh(dot(g, x))


def td_error(r: float, v_now: float, v_prev: float, gamma: float) -> float:
    """eq. 1: TD^e_t = (r_t + gamma * v_t) - v_{t-1}."""
    return (r + gamma * v_now) - v_prev


def act(W: np.ndarray, x: np.ndarray, sd: float, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Actor outputs y (the Gaussian centres) and the executed command a."""
    y = sigmoid(matvec(W, x))
    a = np.clip(y + sd * z, 0.0, 1.0)
    return y, a


def critic_update(w: np.ndarray, x_prev: np.ndarray, td: float, lr: float) -> None:
    """TD(0): move v(x_{t-1}) along the TD error (in place)."""
    w += lr * td * x_prev


def actor_update(W, x_prev, y_prev, a_prev, td: float, lr: float) -> None:
    """Delta rule towards (td > 0) or away from (td < 0) the executed command (in place)."""
    # (lr TD delta_o) x_j, in that order: the kernel's, so the two give the same bits
    W += np.outer(lr * td * ((a_prev - y_prev) * y_prev * (1.0 - y_prev)), x_prev)
