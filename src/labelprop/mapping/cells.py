"""The cells of paper 2's Table 3 ablation (labelprop.mapping.ablation): which segments, which
per-segment scores, which fusion, and the name of each cell's cached variant.

Its own module, importing no numerical library, because the workflow plans every ablation job
from it each time it builds the DAG."""

from __future__ import annotations

# voxel labelling (labelprop.mapping.labelling): the majority vote, or the dense CRF over one unary
UNARIES = ("geometric", "arithmetic", "votes")
FUSIONS = ("vote",) + tuple(f"crf_{u}" for u in UNARIES)
SEGMENTS = ("independent", "consistent", "consistent_nocarry")
SCORES = ("svm", "transferred", "oracle")
PAPER_BASELINE = ("independent", "svm", "vote")
PAPER_OURS = ("consistent", "transferred", "crf_geometric")


def evidence_variants() -> list[tuple[str, str]]:
    """(segments, scores) pairs with evidence of their own."""
    return [
        (seg, scores) for seg in SEGMENTS for scores in SCORES if not (seg == "independent" and scores == "transferred")
    ]


def cells() -> list[tuple[str, str, str]]:
    """Every (segments, scores, fusion) of the grid, in table order."""
    return [
        (seg, scores, fusion)
        for seg, scores in evidence_variants()
        for fusion in (("vote",) if scores == "oracle" else FUSIONS)
    ]


def cell_name(segments: str, scores: str, fusion: str) -> str:
    return f"{segments}-{scores}-{fusion}"
