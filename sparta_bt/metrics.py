"""Evaluation metrics (SparTa Sec. V): EDS, SD, structural accuracy.

- Event Detection Success (EDS): 1 if the labelled events appear, in order, as a
  subsequence of the generated events (extra generated events in between are allowed).
- Segmentation Divergence (SD): (generated - labelled) / labelled; 0 is ideal, positive is
  over-segmentation, negative under-segmentation.
- Structural accuracy: 1 if a skeleton's steps are, in order, the reference steps (same
  moved objects, same receiving graph) and every reference object the reference names is
  among the step's references (``strict``: exactly the step's references). A reference
  may hold ``{unordered: [[steps], [steps]]}``: those groups may come in any order.
"""
from __future__ import annotations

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


def orderings(reference: Sequence[dict]):
    """Every flat step sequence a reference admits (``{unordered: [[...], [...]]}`` in any order)."""
    import itertools

    if not reference:
        yield []
        return
    head, rest = reference[0], reference[1:]
    heads = ([sum(p, []) for p in itertools.permutations([list(next(orderings(g))) for g in head["unordered"]])]
             if "unordered" in head else [[head]])
    for h in heads:
        for tail in orderings(rest):
            yield h + tail


def structural_accuracy(skeleton, reference: Sequence[dict], strict: bool = False) -> int:
    steps = list(skeleton.steps)
    return int(any(len(steps) == len(ref) and all(step_matches(s, r, strict) for s, r in zip(steps, ref))
                   for ref in orderings(reference)))
