"""A run cut into profiles: each descent and each ascent through the water column.

Profiles come from the recorded vertical speed, so any mission (yo-yo, route, spiral, a run
stopped half way) is cut the same way, at the depth the vehicle really turned rather than
where guidance asked it to. A sample is descending or ascending when it moves vertically
faster than ``MIN_VERTICAL_SPEED_MPS``; runs of one direction broken only by short pauses are
one profile; one that spans less than ``MIN_SPAN_M`` of depth is not a profile (trim
wobbles, surface drift).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_VERTICAL_SPEED_MPS = 0.02
MAX_PAUSE_S = 60.0  # a slower stretch inside a profile up to this long does not end it
MIN_SPAN_M = 0.5
DOWN, UP = 1, -1


@dataclass(frozen=True)
class Profiles:
    """``index[i]``: the profile sample ``i`` belongs to (0, 1, ...) or -1 outside any."""

    index: np.ndarray
    direction: np.ndarray  # per profile: DOWN or UP
    first: np.ndarray  # per profile: the index of its first and of its last sample
    last: np.ndarray

    @property
    def count(self) -> int:
        return len(self.direction)


def _runs(sense: np.ndarray) -> list[tuple[int, int, int]]:
    """Maximal runs (first, last, direction) of equal non-zero ``sense``."""
    runs: list[tuple[int, int, int]] = []
    for i, s in enumerate(sense):
        if s == 0:
            continue
        if runs and runs[-1][2] == s and runs[-1][1] == i - 1:
            runs[-1] = (runs[-1][0], i, s)
        else:
            runs.append((i, i, int(s)))
    return runs


def split_profiles(
    t_s: np.ndarray, depth_m: np.ndarray, vertical_speed_mps: np.ndarray
) -> Profiles:
    """Profiles of a series (vertical speed positive rising, as the telemetry records it)."""
    w = np.nan_to_num(np.asarray(vertical_speed_mps, dtype=float))
    sense = np.where(w < -MIN_VERTICAL_SPEED_MPS, DOWN, np.where(w > MIN_VERTICAL_SPEED_MPS, UP, 0))
    merged: list[tuple[int, int, int]] = []
    for first, last, d in _runs(sense):
        if merged:
            f0, l0, d0 = merged[-1]
            # nothing but slow samples between two runs of one direction: one profile
            if (
                d0 == d
                and not np.any(sense[l0 + 1 : first] == -d)
                and (t_s[first] - t_s[l0] <= MAX_PAUSE_S)
            ):
                merged[-1] = (f0, last, d)
                continue
        merged.append((first, last, d))
    kept = [
        (f, last, d) for f, last, d in merged
        if np.ptp(depth_m[f : last + 1]) >= MIN_SPAN_M
    ]  # fmt: skip
    index = np.full(len(t_s), -1, dtype=np.int32)
    for k, (f, last, _) in enumerate(kept):
        index[f : last + 1] = k
    return Profiles(
        index=index,
        direction=np.array([d for _, _, d in kept], dtype=np.int8),
        first=np.array([f for f, _, _ in kept], dtype=np.int64),
        last=np.array([last for _, last, _ in kept], dtype=np.int64),
    )
