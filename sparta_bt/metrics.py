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


def _group_matches(chains: list[list], ref_group: list[list], strict: bool) -> bool:
    if len(chains) != len(ref_group):
        return False
    ref_flat = [list(next(orderings(g))) for g in ref_group]
    for perm in itertools.permutations(range(len(ref_flat))):
        if all(len(c) == len(ref_flat[p]) and all(step_matches(s, r, strict) for s, r in zip(c, ref_flat[p]))
               for c, p in zip(chains, perm)):
            return True
    return False


def structural_accuracy(skeleton, reference: Sequence[dict], strict: bool = False, names: dict | None = None) -> int:
    """1 if the skeleton's steps follow an order the reference admits and each of its
    unordered groups is one of the reference's (the same chains); else 0.

    A skeleton without a group where the reference has one is right when its order is one
    the reference admits (its demonstrations may all have shown one order); a group where
    the reference fixes the order is wrong. ``names`` maps skeleton object names to the
    reference's (objects matched by features, for demonstrations with other names).
    """
    if names:
        skeleton = skeleton.renamed(names)
    steps = list(skeleton.steps)
    if not any(len(steps) == len(ref) and all(step_matches(s, r, strict) for s, r in zip(steps, ref))
               for ref in orderings(reference)):
        return 0
    ref_groups = [r["unordered"] for r in reference if "unordered" in r]
    for g in getattr(skeleton, "unordered", ()):
        chains = [[steps[k] for k in c] for c in g]
        if not any(_group_matches(chains, rg, strict) for rg in ref_groups):
            return 0
    return 1
