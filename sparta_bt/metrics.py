"""Evaluation metrics (SparTa Sec. V): EDS, SD, structural accuracy.

- Event Detection Success (EDS): 1 if the labelled events appear, in order, as a
  subsequence of the generated events (extra generated events in between are allowed).
- Segmentation Divergence (SD): (generated - labelled) / labelled; 0 is ideal, positive is
  over-segmentation, negative under-segmentation.
- Structural accuracy: 1 if a skeleton's steps are, in order, the reference steps (same
  moved objects, same receiving graph) and every reference object the reference names is
  among the step's references (``strict``: exactly the step's references).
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


def structural_accuracy(skeleton, reference: Sequence[dict], strict: bool = False) -> int:
    steps = list(skeleton.steps)
    return int(len(steps) == len(reference) and all(step_matches(s, r, strict) for s, r in zip(steps, reference)))
