"""The exact RTSP for small instances: Held–Karp over (subset of targets, current configuration)."""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import InputError
from .base import GTSPAnswer, GTSPInstance

#: the exact solver refuses instances with more targets than this ...
MAX_EXACT_TARGETS = 12
#: ... or whose Held-Karp work 2^n * N^2 (n targets, N nodes incl. home) exceeds this.
MAX_EXACT_WORK = 10**9


class HeldKarp:
    """Optimal tour by Held–Karp, vectorised over configurations: O(2^n N^2) time, O(2^n N) memory."""

    name = "exact"
    display_name = "Held-Karp"

    def solve(self, instance: GTSPInstance, *, time_limit, seed, effort, progress) -> GTSPAnswer:
        from tqdm.auto import tqdm

        D, cluster = instance.D, instance.cluster
        N = len(cluster)
        n = int(cluster.max())
        work = (1 << n) * N * N if n <= 62 else math.inf
        if n > MAX_EXACT_TARGETS or work > MAX_EXACT_WORK:
            raise InputError(
                f"exact solver is limited to {MAX_EXACT_TARGETS} targets and 2^n * N^2 <= "
                f"{MAX_EXACT_WORK:.0e} (N configurations incl. home); got n={n}, N={N}"
            )
        t0 = time.monotonic()
        bit = np.zeros(N, dtype=np.int64)
        bit[1:] = 1 << (cluster[1:] - 1)
        full = (1 << n) - 1
        dp = np.full((full + 1, N), np.inf)
        parent = np.full((full + 1, N), -1, dtype=np.int32)
        for v in range(1, N):
            dp[bit[v], v] = D[0, v]
            parent[bit[v], v] = 0
        DT = np.ascontiguousarray(D.T)
        states = {"states": int((full + 1) * N)}
        for S in tqdm(range(1, full + 1), desc="exact", disable=not progress, leave=False):
            if S & (S - 1) == 0:
                continue
            if (S & 1023) == 0 and time.monotonic() - t0 > time_limit:
                return GTSPAnswer(None, stopped_by_limit=True, info=states)
            vs = np.flatnonzero(bit & S)
            cand = (
                dp[S ^ bit[vs]] + DT[vs]
            )  # cand[k, u] = best path to u over S \ {cluster(vs[k])}, then u -> vs[k]
            best = np.argmin(cand, axis=1)
            dp[S, vs] = cand[np.arange(len(vs)), best]
            parent[S, vs] = best
        v = int(np.argmin(dp[full] + D[:, 0]))
        seq, S = [], full
        while v != 0:
            seq.append(v)
            v, S = int(parent[S, v]), S ^ int(bit[v])
        return GTSPAnswer(np.asarray([0, *seq[::-1]], dtype=np.int64), optimal=True, info=states)
