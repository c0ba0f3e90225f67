"""Matching objects across demonstrations: the k-assignment problem (SparTa IV-C).

Given k partites (demonstrations) with n_p elements (objects) each and pairwise cost
matrices C[a, b] (n_a x n_b), choose m = min n_p disjoint k-tuples (one element of every
partite each) minimising the total cost, the sum of C[a, b][t_a, t_b] over all tuples t and
all partite pairs a < b. With costs -log(similarity) this maximises the paper's score
s(Phi), the sum of log feature similarities. The problem is NP-hard for k >= 3.

Solvers (``method``):

- ``"A"``: *algorithm A* of Gabrovsek et al. (2020). Start from the smallest partite, one
  tuple per element, then fold in the other partites one at a time: each fold is a
  Hungarian assignment (``scipy.optimize.linear_sum_assignment``) whose cost between a
  tuple and a new element is the sum of that element's cost rows to the tuple's members.
- ``"local"``: algorithm A from several partite orders (all of them up to 5 partites, else
  ``n_orders`` random ones, always smallest first), each improved by local search: every
  partite in turn is taken out of all tuples and re-assigned by a Hungarian step against the
  rest of the tuples, until no re-assignment lowers the cost. Never worse than ``"A"``.
- ``"exact"``: enumeration, for tiny problems and tests.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..features import MATCH_FLOOR


def _cost(costs, a: int, b: int) -> np.ndarray:
    return costs[(a, b)] if (a, b) in costs else costs[(b, a)].T


def total_cost(costs, tuples: np.ndarray) -> float:
    """Total cost of ``tuples`` (m, k)."""
    k = tuples.shape[1]
    return float(sum(_cost(costs, a, b)[tuples[:, a], tuples[:, b]].sum() for a in range(k) for b in range(a + 1, k)))


def _fold(costs, sizes, order) -> np.ndarray:
    k = len(sizes)
    first = order[0]
    tuples = np.full((sizes[first], k), -1)
    tuples[:, first] = np.arange(sizes[first])
    done = [first]
    for p in order[1:]:
        c = sum(_cost(costs, q, p)[tuples[:, q]] for q in done)  # (m, n_p)
        rows, cols = linear_sum_assignment(c)
        tuples = tuples[rows]
        tuples[:, p] = cols
        done.append(p)
    return tuples


def _improve(costs, sizes, tuples: np.ndarray, max_rounds: int = 50) -> np.ndarray:
    k = len(sizes)
    best = total_cost(costs, tuples)
    for _ in range(max_rounds):
        improved = False
        for p in range(k):
            others = [q for q in range(k) if q != p]
            c = sum(_cost(costs, q, p)[tuples[:, q]] for q in others)  # (m, n_p)
            _, cols = linear_sum_assignment(c)
            trial = tuples.copy()
            trial[:, p] = cols
            tc = total_cost(costs, trial)
            if tc < best - 1e-12:
                tuples, best, improved = trial, tc, True
        if not improved:
            break
    return tuples


def _exact(costs, sizes) -> np.ndarray:
    m = min(sizes)
    base = int(np.argmin(sizes))
    others = [p for p in range(len(sizes)) if p != base]
    best, best_t = np.inf, None
    for perms in itertools.product(*[itertools.permutations(range(sizes[p]), m) for p in others]):
        t = np.empty((m, len(sizes)), int)
        t[:, base] = np.arange(m)
        for p, perm in zip(others, perms):
            t[:, p] = perm
        c = total_cost(costs, t)
        if c < best:
            best, best_t = c, t
    # None only when no assignment has a finite total cost (object_costs' costs are always finite)
    return best_t  # type: ignore[return-value]


def k_assignment(costs: dict, sizes, method: str = "A", n_orders: int = 24, seed: int = 0) -> np.ndarray:
    """Tuples ``(min(sizes), k)``: row r holds, per partite, the index of r's element.

    ``costs[(a, b)]`` for a < b (either direction is accepted) is the ``(n_a, n_b)`` cost.
    """
    sizes = [int(s) for s in sizes]
    k = len(sizes)
    if k == 0 or min(sizes) == 0:
        return np.zeros((0, k), int)
    if k == 1:
        return np.arange(sizes[0])[:, None]
    smallest = int(np.argmin(sizes))
    rest = [p for p in range(k) if p != smallest]
    if method == "A":
        return _fold(costs, sizes, [smallest] + rest)
    if method == "exact":
        return _exact(costs, sizes)
    if method != "local":
        raise ValueError(f"unknown k-assignment method {method!r}; expected 'A', 'local' or 'exact'")
    if len(rest) <= 4:
        orders = [[smallest] + list(p) for p in itertools.permutations(rest)]
    else:
        rng = np.random.default_rng(seed)
        orders = [[smallest] + rest] + [[smallest] + list(rng.permutation(rest)) for _ in range(n_orders - 1)]
    best, best_c = None, np.inf
    for order in orders:
        t = _improve(costs, sizes, _fold(costs, sizes, order))
        c = total_cost(costs, t)
        if c < best_c - 1e-12:
            best, best_c = t, c
    # None only when no order gives a finite total cost (object_costs' costs are always finite)
    return best  # type: ignore[return-value]


MISMATCH_COST = 1e6  # a manipulator is never matched to an object that is not one
ROLE_COST = 1e-3  # weight of the role term: breaks ties between objects of equal features only


def roles(demo, events) -> np.ndarray:
    """Per object, where in the demonstration it is first grasped: k / K for the k-th of K
    grasped objects (0 first), 2 for objects never grasped; manipulators 0."""
    out = np.full(demo.n_objects, 2.0)
    out[np.asarray(demo.manipulator)] = 0.0
    order: list[int] = []
    for e in events or ():
        if e.type == "add" and e.to != "world":
            for o in sorted(e.objects):
                k = demo.index(o)
                if k not in order:
                    order.append(k)
    for r, k in enumerate(order):
        out[k] = r / max(len(order), 1)
    return out


def object_costs(demos, events=None, floor: float = MATCH_FLOOR) -> dict:
    """Pairwise costs between the objects of every two demonstrations.

    The cost is -log(max(similarity, floor)) of the objects' features (SparTa IV-C uses
    -log(similarity)). Every object of the smallest demonstration must be matched, so a
    distractor seen in one demonstration only is matched to *something*; with the plain
    log it takes the partner most like it, even when that partner is the true match of
    another object (a remote "like" a plate by 0.2 pushes the plate onto an apple, 0.22).
    Below ``floor`` all similarities mean "not the same object" and cost the same. When ``events``
    (one list per demonstration) are given, a small role term ``ROLE_COST * |r_a - r_b|``
    (:func:`roles`: when the object is first grasped) is added: it is far below any
    feature difference that matters and only decides between objects whose features are
    equal, such as two cups whose names differ only by an arbitrary instance suffix.
    """
    from ..features import similarity

    rl = [roles(d, ev) for d, ev in zip(demos, events)] if events is not None else None
    costs = {}
    for a, b in itertools.combinations(range(len(demos)), 2):
        da, db = demos[a], demos[b]
        if da.features.shape[1] != db.features.shape[1]:
            raise ValueError(
                f"feature vectors of {da.source or 'demonstration %d' % a} and {db.source or 'demonstration %d' % b} "
                f"differ in length ({da.features.shape[1]} vs {db.features.shape[1]})"
            )
        c = -np.log(np.maximum(similarity(da.features, db.features), floor))
        c = c + MISMATCH_COST * (np.asarray(da.manipulator)[:, None] != np.asarray(db.manipulator)[None, :])
        if rl is not None:
            c = c + ROLE_COST * np.abs(rl[a][:, None] - rl[b][None, :])
        costs[(a, b)] = c
    return costs


def match_objects(demos, events=None, method: str = "A", floor: float = MATCH_FLOOR) -> np.ndarray:
    """Phi: ``(|O^-|, N)`` object indices, one row per object matched across all demonstrations."""
    return k_assignment(object_costs(demos, events, floor), [d.n_objects for d in demos], method=method)
