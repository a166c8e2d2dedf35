"""Hand-computed TD errors and updates (eqs. 1-3) on small known cases."""

import math

import numpy as np
import pytest

from tdcbim.model import actor_critic as ac
from tdcbim.model import selector as sel


def test_td_error_on_a_two_state_chain():
    """eq. 1 on x_{t-1} = [1, 0], x_t = [0, 1], w = [0.5, 0.2], r = 1, gamma = 0.9:
    TD = 1 + 0.9 * 0.2 - 0.5 = 0.68; critic lr 0.1 moves w[0] to 0.5 + 0.068 = 0.568."""
    w = np.array([0.5, 0.2])
    x_prev, x = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    td = ac.td_error(1.0, w @ x, w @ x_prev, 0.9)
    assert td == pytest.approx(0.68)
    ac.critic_update(w, x_prev, td, 0.1)
    np.testing.assert_allclose(w, [0.568, 0.2])


def test_actor_moves_towards_the_executed_command_when_td_positive():
    """y = sigmoid(0) = 0.5, executed a = 0.7, TD = +0.5, lr 0.2, x = [1, 2]:
    dW = 0.2 * 0.5 * (0.7 - 0.5) * 0.25 * x = [0.005, 0.01]; with TD < 0 the sign flips."""
    W = np.zeros((2, 2))
    y = ac.sigmoid(W @ np.ones(2))
    a = np.array([0.7, 0.3])
    x = np.array([1.0, 2.0])
    ac.actor_update(W, x, y, a, 0.5, 0.2)
    np.testing.assert_allclose(W, [[0.005, 0.01], [-0.005, -0.01]])
    W2 = np.zeros((2, 2))
    ac.actor_update(W2, x, y, a, -0.5, 0.2)
    np.testing.assert_allclose(W2, -W)
    assert ac.sigmoid(W @ x)[0] > 0.5  # output 0 moved towards the executed 0.7


def test_reinforcer_output_is_bounded():
    """The reinforcer's reward lies in [-1, 1] whatever its genes: tanh(10) ~ 1."""
    g = np.full(37, 10.0)
    assert ac.reinforcer_reward(g, np.ones(37)) == pytest.approx(math.tanh(370.0))
    assert -1.0 <= ac.reinforcer_reward(-g, np.ones(37)) <= 1.0


def test_selector_probabilities_and_pick():
    """Outputs [0, ln 3] -> s = [0.5, 0.75], p = [0.4, 0.6]; with 10% uniform mix
    p = 0.9 * [0.4, 0.6] + 0.05 = [0.41, 0.59]; u = 0.405 picks 0, u = 0.415 picks 1."""
    W = np.array([[0.0], [math.log(3.0)]])
    s, p = sel.probabilities(W, np.ones(1), 0.0)
    np.testing.assert_allclose(s, [0.5, 0.75])
    np.testing.assert_allclose(p, [0.4, 0.6])
    _, p = sel.probabilities(W, np.ones(1), 0.1)
    np.testing.assert_allclose(p, [0.41, 0.59])
    assert sel.pick(p, 0.405) == 0 and sel.pick(p, 0.415) == 1


def test_selector_reward_is_the_signed_expert_td():
    """eq. 3: TD-CB-IM rewards the selector with TD^e (signed); |TD^e| is the ablation."""
    assert sel.intrinsic_reward("td", -0.3, 0.9) == -0.3
    assert sel.intrinsic_reward("abs_td", -0.3, 0.9) == 0.3
    assert sel.intrinsic_reward("reward", -0.3, 0.9) == 0.9
    # selector TD (eq. 3) with V(x_{t-1}) = 0.1, V(x_t) = 0.2, gamma 0.9, TD^e = -0.3:
    assert ac.td_error(-0.3, 0.2, 0.1, 0.9) == pytest.approx(-0.3 + 0.18 - 0.1)


@pytest.mark.parametrize("rule", sel.SELECTOR_RULES)
def test_selector_update_raises_the_pick_when_td_positive(rule):
    """s = [0.5, 0.5], pick 0, TD = +1, lr 1, x = [1]: unit 0 += 0.125 (either rule);
    unit 1 -= 0.125 under onehot, unchanged under picked."""
    W = np.zeros((2, 1))
    s = np.array([0.5, 0.5])
    sel.actor_update(W, np.ones(1), s, 0, 1.0, 1.0, rule)
    np.testing.assert_allclose(W, [[0.125], [-0.125 if rule == "onehot" else 0.0]])
    _, p = sel.probabilities(W, np.ones(1), 0.0)
    assert p[0] > 0.5
    W2 = np.zeros((2, 1))
    sel.actor_update(W2, np.ones(1), s, 0, -1.0, 1.0, rule)
    np.testing.assert_allclose(W2, -W)


def test_selector_update_by_rule_worked_by_hand():
    """3 units, s = [0.5, 0.8, 0.2], pick k = 1, TD = 0.5, lr = 0.4, x_{t-1} = [1, 0.5].

    picked: only row 1 moves, by lr TD (1 - s_1) s_1 (1 - s_1) x
            = 0.2 * (0.2 * 0.8 * 0.2) * [1, 0.5] = 0.2 * 0.032 * [1, 0.5] = [0.0064, 0.0032];
            rows 0 and 2 keep their weights.
    onehot: row 1 the same (target 1); row k != 1 by lr TD (0 - s_k) s_k (1 - s_k) x:
            row 0: 0.2 * (-0.5 * 0.5 * 0.5) = -0.025   -> [-0.025, -0.0125]
            row 2: 0.2 * (-0.2 * 0.2 * 0.8) = -0.0064  -> [-0.0064, -0.0032]
            (TD > 0: the unpicked units are pushed towards 0; TD < 0 flips every sign).
    """
    W0 = np.array([[0.1, -0.2], [0.3, 0.0], [-0.1, 0.2]])
    x, s = np.array([1.0, 0.5]), np.array([0.5, 0.8, 0.2])
    W = W0.copy()
    sel.actor_update(W, x, s, 1, 0.5, 0.4, "picked")
    np.testing.assert_array_equal(W[[0, 2]], W0[[0, 2]])
    np.testing.assert_allclose(W[1] - W0[1], [0.0064, 0.0032], rtol=0, atol=1e-15)
    W = W0.copy()
    sel.actor_update(W, x, s, 1, 0.5, 0.4, "onehot")
    np.testing.assert_allclose(W - W0, [[-0.025, -0.0125], [0.0064, 0.0032], [-0.0064, -0.0032]], rtol=0, atol=1e-15)
    assert np.all(W[[0, 2]] @ x < W0[[0, 2]] @ x)  # the unpicked units' outputs fall towards 0
    W = W0.copy()
    sel.actor_update(W, x, s, 1, -0.5, 0.4, "onehot")
    np.testing.assert_allclose(W - W0, [[0.025, 0.0125], [-0.0064, -0.0032], [0.0064, 0.0032]], rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="unknown selector rule"):
        sel.actor_update(W, x, s, 1, 0.5, 0.4, "all")
