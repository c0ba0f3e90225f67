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

import itertools
from collections.abc import Sequence


def eds(labelled: Sequence, generated: Sequence) -> int:
    it = iter([e.key() for e in generated])
    return int(all(any(g == want for g in it) for want in (e.key() for e in labelled)))


def sd(labelled: Sequence, generated: Sequence) -> float:
    if not labelled:
        raise ValueError("segmentation divergence needs at least one labelled event")
    return (len(generated) - len(labelled)) / len(labelled)


def step_matches(step, ref: dict, strict: bool = False) -> bool:
    if set(step.objects) != set(ref["objects"]) or step.to != ref["to"]:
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
        rest = chains[:k] + [c[1:]] + chains[k + 1:]
        for tail in _interleavings(rest):
            yield [c[0]] + tail


def orderings(reference: Sequence[dict]):
    """Every flat step sequence a reference admits: an ``{unordered: [[...], [...]]}`` group's
    chains may come in any order or interleave (each chain keeps its own order)."""
    if not reference:
        yield []
        return
    head, rest = reference[0], reference[1:]
    heads = (list(_interleavings([list(next(orderings(g))) for g in head["unordered"]]))
             if "unordered" in head else [[head]])
    for h in heads:
        for tail in orderings(rest):
            yield h + tail


def skeleton_orderings(skeleton):
    """Every flat step sequence a skeleton admits (its unordered groups' chains interleaved)."""
    parts = []
    for item in skeleton.structure():
        if isinstance(item, dict):
            parts.append(list(_interleavings([list(c) for c in item["unordered"]])))
        else:
            parts.append([[item]])
    for combo in itertools.product(*parts):
        yield [s for part in combo for s in part]


MAX_ORDERINGS = 5000


def _matches(steps, ref, strict) -> bool:
    return len(steps) == len(ref) and all(step_matches(s, r, strict) for s, r in zip(steps, ref))


def structural_accuracy(skeleton, reference: Sequence[dict], strict: bool = False, names: dict | None = None) -> int:
    """1 if every step order the skeleton admits is one the reference admits; else 0.

    Steps match when they move the same objects into the same graph with the reference's
    placement objects among theirs. A skeleton that fixes an order where the reference
    leaves it free is right (its demonstrations may all have shown that order); one that
    leaves free what the reference fixes is wrong. ``names`` maps skeleton object names to
    the reference's (objects matched by features, for demonstrations with other names).
    """
    if names:
        skeleton = skeleton.renamed(names)
    refs = list(itertools.islice(orderings(reference), MAX_ORDERINGS))
    seen = 0
    for steps in skeleton_orderings(skeleton):
        seen += 1
        if seen > MAX_ORDERINGS or not any(_matches(steps, r, strict) for r in refs):
            return 0
    return int(seen > 0)


def partial_order_recovered(skeleton, reference: Sequence[dict], strict: bool = False, names: dict | None = None) -> int:
    """1 if the skeleton is right (:func:`structural_accuracy`) and admits every order the reference admits."""
    if not structural_accuracy(skeleton, reference, strict, names):
        return 0
    if names:
        skeleton = skeleton.renamed(names)
    mine = list(itertools.islice(skeleton_orderings(skeleton), MAX_ORDERINGS))
    return int(all(any(_matches(m, r, strict) for m in mine)
                   for r in itertools.islice(orderings(reference), MAX_ORDERINGS)))
