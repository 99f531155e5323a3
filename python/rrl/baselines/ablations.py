"""The study's two ends of the coding spectrum: what rrl's sparse code is compared with.

``localist`` keeps rrl's learning rule and changes the code: one feature detector per
discretised state, so that exactly one feature is active at a time. ``backprop`` keeps
the task and changes the learner: a small dense network trained by backpropagation, the
paper's "completely distributed" end. Both drive the same ``rrl.World`` and
``rrl.Teacher`` with the same world seeding as ``rrl.run``, learn online with no
episodes, and return metrics with the columns of ``rrl.baselines.q_learning``
(``step, reward, action, hit, bumper_front, bumper_rear, x, y, heading``) plus a few
of their own, so ``rrl.analysis`` reads them alike. Both are deterministic for a seed.

The localist network is MODEL.md §1.2's rule unchanged; only its sizes, three parameters and
its initial input weights differ from the paper's (see :class:`LocalistConfig`):
``W`` is the identity (each feature hears exactly its own state, and column
normalisation keeps that single weight at 1, within an f32 rounding, so W never
moves), the feature noise is 0,
and the winner-take-all is global with no partly active neighbours. Then ``G`` is the
one-hot code of the state, ``P = G·W̄`` is a table of state values learned by the
predictor's TD rule (B.5), and ``W'`` is a per-state action preference learned by eq. 25.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pandas as pd

from .. import _rrl
from ..runs import world_seed
from .classic import COLUMNS, discrete_state, metrics_row

__all__ = [
    "COLUMNS",
    "BackpropConfig",
    "LocalistConfig",
    "backprop",
    "localist",
    "localist_network",
]

# --- localist: rrl's rule, one feature per discretised state -------------------------


@dataclass(frozen=True)
class LocalistConfig:
    """The localist code and the network parameters it changes from the paper's.

    Every parameter not named here keeps its Appendix D value (``alpha_out``,
    ``lambda_``, ``mu``, ``upsilon``, ``noise_a``, ``accum_rate``, ``tau``, ...): the
    point is rrl's rule on a different code, not a re-tuned learner.
    """

    bins: tuple[float, ...] = (0.4,)
    """Edges (m) that cut each sonar's range into intervals: ``4 * (len(bins)+1)**5``
    states. On tuning seeds 100..109 one edge at 0.4 m (128 states) reached competence
    in a median of 173 steps (2.0% final hits) against 255 (1.5%) for
    ``q_learning``'s ``(0.4, 1.0)`` (972 states), at 36 instead of 910 µs per step
    (the core's W is dense, n_states x n_states); 0.5 m and 0.7 m did no better."""
    noise_f: float = 0.0
    """Feature noise (eq. 1). Paper: 0.05. At 0 the active feature's net input and G
    are 1 and every other feature's are 0; the paper's noise would leave the same
    single winner but jitter its activity through the sliding threshold (A.1-A.2)."""
    local_neighborhood: int = 0
    """N' (eq. 3). Paper: 1. At 0 no neighbour of the winner is partly active."""
    global_wta: bool = True
    """Winner-take-all over the whole field (``neighborhood = n_states - 1``). With one
    non-zero net input only one feature can win at any reach; this makes it explicit."""

    @property
    def n_states(self) -> int:
        """Number of discretised states, which is also the number of features."""
        return 4 * (len(self.bins) + 1) ** 5


def localist_network(config: LocalistConfig | None = None, seed: int = 0) -> _rrl.Network:
    """An ``rrl.Network`` with one feature per state: ``n_inputs = n_features =
    n_states``, W (``w_in``, ``mask_in``) the identity; W', the predictor and the
    solidification start as MODEL.md §1.1 says and learn by MODEL.md §1.2."""
    cfg = config or LocalistConfig()
    n = cfg.n_states
    net = _rrl.Network(
        n_inputs=n,
        n_features=n,
        n_actions=_rrl.N_ACTIONS,
        seed=seed,
        noise_f=cfg.noise_f,
        local_neighborhood=cfg.local_neighborhood,
        neighborhood=n - 1 if cfg.global_wta else 5,
    )
    state = net.state()
    eye = np.eye(n, dtype=bool)
    state["mask_in"] = eye
    state["w_in"] = eye.astype(np.float32)  # eq. 6 on this mask: 1/b_j = 1
    state["elig_in"] = np.zeros((n, n), np.float32)
    net.set_state(state)
    return net


def localist(
    arena: str | _rrl.Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: LocalistConfig | None = None,
) -> pd.DataFrame:
    """Run the localist network online for ``steps`` control steps; per-step metrics.

    Besides :data:`COLUMNS`: ``state`` (the discretised state fed as a one-hot input),
    ``n_winners`` and ``n_active`` (features with G > 0), both 1 at every step by
    construction, and ``r_internal`` (R', eq. 20)."""
    cfg = config or LocalistConfig()
    world = _rrl.World(arena, seed=world_seed(seed))
    judge = _rrl.Teacher.load(teacher)
    net = localist_network(cfg, seed)
    inputs = np.zeros(cfg.n_states, np.float32)
    reward: float | None = None
    rows = []
    for t in range(steps):
        s = discrete_state(world.reading, cfg.bins)
        inputs[:] = 0.0
        inputs[s] = 1.0
        a = net.step(inputs, reward)
        report = net.last_step()
        out = world.step(a)
        reward = judge.reinforcement(a, out.reading)
        extra = [s, int(report["winners"].sum()), int(np.count_nonzero(report["g"]))]
        rows.append([*metrics_row(t, reward, a, out), *extra, float(report["r_internal"])])
    return pd.DataFrame(rows, columns=[*COLUMNS, "state", "n_winners", "n_active", "r_internal"])


# --- backprop: a small dense actor-critic ---------------------------------------------


@dataclass(frozen=True)
class BackpropConfig:
    """A one-step actor-critic on one tanh hidden
    layer shared by a softmax actor and a linear critic, trained online by plain SGD
    on the same 22 coded inputs (MODEL.md §2) and the teacher's R.

    Tuned briefly on seeds 100..109 (not the benchmark's 0..19), policy 3B in ``room``,
    2000 steps: these settings reached competence on all ten seeds (median 261 steps)
    and ended with 0.35% hits (mean over the last 200 steps). In a first sweep (made
    with an optimistic initial V, which turned out not to matter), rates of 0.1
    reached competence sooner (median 198) but ended with 8% hits; 0.2 for the actor
    with 0.05 for the critic ended with 41%; 0.02 was slower (267). 16 hidden units,
    gamma 0.5 or 0, no entropy bonus, or separate actor and critic hidden layers
    changed little (within seed noise).
    """

    hidden: int = 32
    """Hidden tanh units."""
    gamma: float = 0.85
    """Discount of the TD(0) critic (the same as rrl's lambda_)."""
    lr_actor: float = 0.05
    """SGD step of the policy-gradient term δ·∇log π(a|s)."""
    lr_critic: float = 0.05
    """SGD step of the semi-gradient TD(0) term δ·∇V(s)."""
    entropy: float = 0.01
    """Weight of the entropy bonus on the policy (keeps it exploring)."""
    actor_init: float = 0.1
    """Scale of the actor's initial output weights (near-uniform first policy)."""


Array = npt.NDArray[np.float64]


class _ActorCritic:
    """Weights and the forward and backward passes; float64, seeded initialisation."""

    w1: Array
    wa: Array

    def __init__(self, n_in: int, cfg: BackpropConfig, rng: np.random.Generator) -> None:
        h, n_act = cfg.hidden, _rrl.N_ACTIONS
        self.cfg = cfg
        self.w1 = rng.normal(0.0, 1.0 / np.sqrt(n_in), (h, n_in))  # LeCun normal
        self.b1 = np.zeros(h)
        self.wa = cfg.actor_init * rng.normal(0.0, 1.0 / np.sqrt(h), (n_act, h))
        self.ba = np.zeros(n_act)
        self.wv = np.zeros(h)
        self.bv = 0.0

    def hidden(self, x: Array) -> Array:
        return np.tanh(self.w1 @ x + self.b1)

    def log_policy(self, h: Array) -> Array:
        logits = self.wa @ h + self.ba
        m = logits.max()
        logp: Array = logits - (m + np.log(np.exp(logits - m).sum()))  # log-softmax
        return logp

    def value(self, h: Array) -> float:
        return float(self.wv @ h + self.bv)

    def update(self, x: Array, h: Array, logp: Array, a: int, d: float) -> None:
        """One SGD step on the actor-critic objective, given the TD error ``d``."""
        c = self.cfg
        p = np.exp(logp)
        dlogits = -p
        dlogits[a] += 1.0  # ∇ log π(a|s) w.r.t. the logits
        dentropy = -p * (logp + float(-(p * logp).sum()))  # ∇ H(π) w.r.t. the logits
        ga = c.lr_actor * (d * dlogits + c.entropy * dentropy)
        gv = c.lr_critic * d
        gh = self.wa.T @ ga + self.wv * gv  # both heads share the hidden layer
        self.wa += np.outer(ga, h)
        self.ba += ga
        self.wv += gv * h
        self.bv += gv
        gz = gh * (1.0 - h * h)  # tanh'
        self.w1 += np.outer(gz, x)
        self.b1 += gz


def backprop(
    arena: str | _rrl.Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: BackpropConfig | None = None,
) -> pd.DataFrame:
    """Run the actor-critic online for ``steps`` control steps; per-step metrics.

    Besides :data:`COLUMNS`: ``value`` (the critic's V of the state acted in) and
    ``td_error`` (δ = R + gamma·V(s') - V(s), the counterpart of rrl's R')."""
    cfg = config or BackpropConfig()
    world = _rrl.World(arena, seed=world_seed(seed))
    judge = _rrl.Teacher.load(teacher)
    rng = np.random.default_rng(seed)
    net = _ActorCritic(world.n_inputs, cfg, rng)
    x = world.encode().astype(np.float64)
    h = net.hidden(x)
    rows = []
    for t in range(steps):
        logp = net.log_policy(h)
        a = int(rng.choice(_rrl.N_ACTIONS, p=np.exp(logp)))
        out = world.step(a)
        r = judge.reinforcement(a, out.reading)
        x2 = world.encode().astype(np.float64)
        h2 = net.hidden(x2)
        v = net.value(h)
        d = r + cfg.gamma * net.value(h2) - v  # TD(0), continuing: no terminal states
        net.update(x, h, logp, a, d)
        rows.append([*metrics_row(t, r, a, out), v, d])
        x, h = x2, net.hidden(x2)  # the next state's features under the updated weights
    return pd.DataFrame(rows, columns=[*COLUMNS, "value", "td_error"])
