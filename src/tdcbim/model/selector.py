"""The selector: an actor-critic that picks, every step, the expert that acts (reference).

actor     s = sigmoid(W_s x)               one sigmoid unit per expert
          p = s / sum(s)                   normalised into probabilities (FACT)
          p <- (1 - m) p + m / E           childhood only: a share m of uniform pick
                                           (RECON, m = 0.1; stops early lock-in)
          k ~ p                            a new pick every step (but below)
critic    V = w_s . x
reward    childhood, TD-CB-IM:   rho_t = TD^e_t, the signed TD error of the expert
                                 it picked at t-1                         (eq. 3)
          (ablations: |TD^e_t|, the expert's reinforcer reward r^e_t, or a random
          selector that does not learn)
          adulthood: rho_t = r^k_t, the extrinsic reward of sub-task k    (eq. 2)
TD error  TD_t = (rho_t + gamma V(x_t)) - V(x_{t-1})             (eqs. 2 and 3)
          a trial that reaches its target ends: TD_t = rho_t - V(x_{t-1})
critic    w_s <- w_s + lr_c TD_t x_{t-1}
actor     a delta rule on the pick k of t-1, by learning.selector_rule (RECON):
          picked             W_s[k] <- W_s[k] + lr_a TD_t (1 - s_k) s_k (1 - s_k) x_{t-1}
                             only the picked unit learns: raised when TD_t > 0, lowered
                             when TD_t < 0; the other rows are untouched
          onehot  (default)  W_s <- W_s + lr_a TD_t ((onehot(k) - s) * s * (1 - s)) x_{t-1}^T
                             every unit moves towards the one-hot pick: the picked one
                             as above, the others lowered when TD_t > 0, raised when < 0
          The rule applies wherever the selector learns: childhood (eq. 3), adulthood (eq. 2).
options   learning.adult_selector option (RECON, beyond the paper; adulthood only): the
          pick k made at step d is held until the colour in view changes or the trial
          ends, tau steps later; the selector learns then, once, from x_d, s_d and k:
          TD = (gamma^(tau-1) rho_t + gamma^tau V(x_t)) - V(x_d)    (SMDP; tau = 1: eq. 2)
          (reference.adulthood)
"""

from __future__ import annotations

import numpy as np

from tdcbim.model.actor_critic import sigmoid
from tdcbim.model.ordered import matvec, total

SELECTOR_RULES = ("picked", "onehot")  # learning.selector_rule; the index is the code the kernel reads


def probabilities(W: np.ndarray, x: np.ndarray, mix: float) -> tuple[np.ndarray, np.ndarray]:
    """Sigmoid outputs s and pick probabilities p (with a share `mix` of uniform)."""
    s = sigmoid(matvec(W, x))
    p = s / total(s)  # summed left to right, as the kernel's _pick does
    return s, (1.0 - mix) * p + mix / len(s)


def pick(p: np.ndarray, u: float) -> int:
    """Roulette-wheel pick of an expert with probabilities p, from a uniform u in [0, 1)."""
    c = 0.0
    for k in range(len(p) - 1):
        c += p[k]
        if u < c:
            return k
    return len(p) - 1


def intrinsic_reward(signal: str, td_e: float, r_e: float) -> float:
    """The selector's childhood reward: eq. 3 (td) or one of the ablations."""
    if signal == "td":
        return td_e  # eq. 3: the selector is rewarded by the expert's signed TD error
    if signal == "abs_td":
        return abs(td_e)
    if signal == "reward":
        return r_e
    return 0.0


def actor_update(W, x_prev, s_prev, k_prev: int, td: float, lr: float, rule: str) -> None:
    """Delta rule on the pick k_prev (in place), by `rule` (one of SELECTOR_RULES):
    picked: only row k_prev, towards 1 when td > 0 and away when td < 0;
    onehot: every row towards one-hot(k_prev) when td > 0, away when td < 0."""
    if rule == "picked":
        s = s_prev[k_prev]
        W[k_prev] += lr * td * ((1.0 - s) * s * (1.0 - s)) * x_prev
        return
    if rule != "onehot":
        raise ValueError(f"unknown selector rule {rule!r} (allowed: {', '.join(SELECTOR_RULES)})")
    target = np.zeros_like(s_prev)
    target[k_prev] = 1.0
    # (lr TD delta_k) x_j, in that order: the kernel's, so the two give the same bits
    W += np.outer(lr * td * ((target - s_prev) * s_prev * (1.0 - s_prev)), x_prev)
