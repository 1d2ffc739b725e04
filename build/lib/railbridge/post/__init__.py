"""Post-processing: midspan maxima, dynamic load and displacement factors."""

from railbridge.post.midspan import midspan_segment_mask, midspan_weights
from railbridge.post.summary import Summary, summarize

__all__ = ["Summary", "midspan_segment_mask", "midspan_weights", "summarize"]
