"""The SparTa learner plugin (registered as ``sparta`` in ``sparta_bt.learners``)."""
from .segmentation import SegmentParams, segment

__all__ = ["SegmentParams", "segment"]
