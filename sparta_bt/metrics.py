"""Evaluation metrics (SparTa Sec. V): EDS, SD, structural accuracy.

- Event Detection Success (EDS): 1 if the labelled events appear, in order, as a
  subsequence of the generated events (extra generated events in between are allowed).
- Segmentation Divergence (SD): (generated - labelled) / labelled; 0 is ideal, positive is
  over-segmentation, negative under-segmentation.
- Structural accuracy: 1 if a skeleton's steps are, in order, the reference steps (same
  moved objects, same receiving graph) and every reference object the reference names is
  among the step's references (``strict``: exactly the step's references). A reference
  may hold ``{unordered: [[steps], [steps]]}``: those chains may come in any order or
  interleave; an unordered group the skeleton learned must be one of the reference's.
"""

from __future__ import annotations

from collections.abc import Sequence


def eds(labelled: Sequence, generated: Sequence) -> int:
    """Event Detection Success: 1 if the labelled events occur, in order, among the generated ones; else 0."""
    it = iter([e.key() for e in generated])
    return int(all(any(g == want for g in it) for want in (e.key() for e in labelled)))


def event_matching(labelled: Sequence, generated: Sequence) -> list[int | None]:
    """For each labelled event, the index of the generated event it is matched with, or None (a miss).

    The matching EDS judges: labelled and generated events paired in order (the same
    :meth:`~sparta_bt.events.Event.key`), as many labelled events as an in-order pairing can
    hold (a longest common subsequence; among equal ones, the earliest generated events).
    EDS is 1 exactly when no labelled event is missed; generated events no labelled one is
    paired with are the extra ones SD counts.
    """
    a = [e.key() for e in labelled]
    b = [e.key() for e in generated]
    n, m = len(a), len(b)
    best = [[0] * (m + 1) for _ in range(n + 1)]  # best[i][j]: pairs within a[i:], b[j:]
    for i in range(n - 1, -1, -1):
        for j in range(m - 1, -1, -1):
            best[i][j] = best[i + 1][j + 1] + 1 if a[i] == b[j] else max(best[i + 1][j], best[i][j + 1])
    out: list[int | None] = [None] * n
    i = j = 0
    while i < n and j < m:
        if a[i] == b[j] and best[i][j] == best[i + 1][j + 1] + 1:
            out[i] = j
            i, j = i + 1, j + 1
        elif best[i][j + 1] >= best[i + 1][j]:
            j += 1
        else:
            i += 1
    return out


def sd(labelled: Sequence, generated: Sequence) -> float:
    """Segmentation Divergence ``(generated - labelled) / labelled`` in event counts; 0 is ideal."""
    if not labelled:
        raise ValueError("segmentation divergence needs at least one labelled event")
    return (len(generated) - len(labelled)) / len(labelled)


def step_matches(step, ref: dict, strict: bool = False) -> bool:
    """Whether a skeleton step matches reference step ``ref``: same type, objects and graph, and its references.

    The reference's ``reference`` objects must be among the step's (``strict``: exactly the step's).
    """
    if set(step.objects) != set(ref["objects"]) or step.to != ref["to"]:
        return False
    if getattr(step, "type", "add") != ref.get("type", "add"):
        return False
    want = set(ref.get("reference", ()) or ())
    have = set(step.references)
    return have == want if strict else want <= have


def _interleavings(chains: list[list]):
    """Every merge of the ``chains`` that keeps each chain's own order."""
    chains = [c for c in chains if c]
    if not chains:
        yield []
        return
    for k, c in enumerate(chains):
        rest = chains[:k] + [c[1:]] + chains[k + 1 :]
        for tail in _interleavings(rest):
            yield [c[0]] + tail


def orderings(reference: Sequence[dict]):
    """Every flat step sequence a reference admits: an ``{unordered: [[...], [...]]}`` group's
    chains may come in any order or interleave (each chain keeps its own order)."""
    if not reference:
        yield []
        return
    head, rest = reference[0], reference[1:]
    heads = (
        list(_interleavings([list(next(orderings(g))) for g in head["unordered"]])) if "unordered" in head else [[head]]
    )
    for h in heads:
        for tail in orderings(rest):
            yield h + tail


def _precedence(elements) -> tuple[list, set]:
    """Items in order and the pairs (i, j) an order must keep: i before j.

    ``elements`` is a list of steps and ``{"unordered": [chain, ...]}`` groups. Steps of
    different elements keep the elements' order; within a group, each chain keeps its own.
    """
    items: list = []
    prec: set = set()
    placed: list = []
    for el in elements:
        if isinstance(el, dict) and "unordered" in el:
            chains = [
                list(next(orderings(c))) if any(isinstance(x, dict) and "unordered" in x for x in c) else list(c)
                for c in el["unordered"]
            ]
            idx = []
            for c in chains:
                ids = list(range(len(items), len(items) + len(c)))
                items += c
                prec |= {(a, b) for k, a in enumerate(ids) for b in ids[k + 1 :]}
                idx += ids
        else:
            idx = [len(items)]
            items.append(el)
        prec |= {(a, b) for a in placed for b in idx}
        placed += idx
    return items, prec


MAX_ASSIGNMENTS = 10000


def _assignments(steps, refs, strict):
    """Bijections skeleton step -> reference step that match (backtracking, at most MAX_ASSIGNMENTS)."""
    cands = [[r for r, ref in enumerate(refs) if step_matches(s, ref, strict)] for s in steps]
    out: list[list[int]] = []

    def go(k, used, acc):
        if len(out) >= MAX_ASSIGNMENTS:
            return
        if k == len(steps):
            out.append(list(acc))
            return
        for r in cands[k]:
            if r not in used:
                used.add(r)
                acc.append(r)
                go(k + 1, used, acc)
                acc.pop()
                used.discard(r)

    if len(steps) == len(refs):
        go(0, set(), [])
    return out


def _compare(skeleton, reference, strict, names) -> tuple[bool, bool]:
    """(sound, complete): the skeleton admits only / all of the step orders the reference admits."""
    if names:
        skeleton = skeleton.renamed(names)
    steps, p_s = _precedence(skeleton.structure())
    refs, p_r = _precedence(list(reference))
    best = (False, False)
    for sigma in _assignments(steps, refs, strict):
        inv = {r: k for k, r in enumerate(sigma)}
        sound = all((inv[a], inv[b]) in p_s for a, b in p_r)
        if sound:
            complete = all((sigma[a], sigma[b]) in p_r for a, b in p_s)
            best = (True, best[1] or complete)
            if complete:
                break
    return best


def structural_accuracy(skeleton, reference: Sequence[dict], strict: bool = False, names: dict | None = None) -> int:
    """1 if every step order the skeleton admits is one the reference admits; else 0.

    Steps match when they move the same objects into the same graph with the reference's
    placement objects among theirs. A skeleton that fixes an order where the reference
    leaves it free is right (its demonstrations may all have shown that order); one that
    leaves free what the reference fixes is wrong. ``names`` maps skeleton object names to
    the reference's (objects matched by features, for demonstrations with other names).
    Decided on the precedence constraints, not by listing orders.
    """
    return int(_compare(skeleton, reference, strict, names)[0])


def partial_order_recovered(
    skeleton, reference: Sequence[dict], strict: bool = False, names: dict | None = None
) -> int:
    """1 if the skeleton is right (:func:`structural_accuracy`) and admits every order the reference admits."""
    return int(all(_compare(skeleton, reference, strict, names)))
