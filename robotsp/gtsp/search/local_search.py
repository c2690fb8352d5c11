"""The iterated local search: the descent (moves until none gains, alternating with the exact configuration
choice for the whole order, "cluster optimisation"), the kicks (double bridges and configuration kicks) and
the rounds that settle each kicked tour against the best."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .moves import commit, evaluate, f_free, f_link, relax, try_target
from .tour import (
    Count,
    clear_queue,
    copy_state,
    edge,
    find,
    jit,
    nxt,
    pop,
    push,
    refresh_all,
    rotate,
    tour_cost,
    verify,
)


class TourDP(NamedTuple):
    """Scratch space of the whole-tour dynamic programme, and the configuration a kick holds per id (-1:
    free)."""

    v: np.ndarray
    v2: np.ndarray
    back: np.ndarray
    newcfg: np.ndarray
    hold: np.ndarray


def new_dp(n1: int, mmax: int) -> TourDP:
    return TourDP(
        np.zeros(mmax), np.zeros(mmax), np.zeros((n1 + 1, mmax), np.int64), np.zeros(n1, np.int64),
        np.full(n1, -1, np.int64),
    )  # fmt: skip


@jit
def cluster_opt(P, S, Q, D, fs, counters, eps, check, forced):
    """Exact configuration choice for the whole current order (the layered DP home -> ... -> home),
    adopted if it gains more than eps, the changed targets queued; True if adopted. With ``forced``, the
    targets with D.hold >= 0 keep that configuration and the result is adopted whatever its cost."""
    m, nb_off, pool = P.m, P.nb_off, P.pool
    tour, cfg = S.tour, S.cfg
    v, v2, back, newcfg, hold = D.v, D.v2, D.back, D.newcfg, D.hold
    n1 = len(tour)
    v[0] = 0.0
    for s in range(1, n1 + 1):
        a, b = tour[s - 1], tour[s % n1]
        e = find(P, a, b)
        if e < 0:
            return False
        relax(pool, m, nb_off[e], a, b, v, v2, back, s, hold[b] if forced else -1)
    total = v[0]
    if not (total < fs[0] - eps or (forced and total < np.inf)):
        return False
    j = 0
    for s in range(n1, 0, -1):
        j = back[s, j]
        newcfg[tour[s - 1]] = j
    for k in range(1, n1):
        x = tour[k]
        if newcfg[x] != cfg[x]:
            cfg[x] = newcfg[x]
            push(Q, x)
            push(Q, tour[k - 1])
            push(Q, tour[nxt(k, n1)])
    refresh_all(P, S)
    fs[0] = tour_cost(P, S)
    if not forced:
        counters[Count.CLUSTER] += 1
    if check:
        verify(P, S, fs, counters, 1e-9)
    return True


@jit
def local_search(P, S, W, Q, fs, counters, mask, eps, check):
    """Local search over the queued targets until no move gains (no cluster optimisation)."""
    while Q.state[1] > 0:
        t = pop(Q)
        if try_target(t, P, S, W, Q, fs, counters, mask, eps, check):
            push(Q, t)
        if counters[Count.ERROR]:
            return


@jit
def descend(P, S, W, Q, D, fs, counters, mask, eps, check):
    """Local search over the queued targets until no move gains, then cluster optimisation, until neither
    gains."""
    while True:
        local_search(P, S, W, Q, fs, counters, mask, eps, check)
        if counters[Count.ERROR]:
            return
        if not cluster_opt(P, S, Q, D, fs, counters, eps, check, np.bool_(False)):
            return


@jit
def rand(rs):
    """xorshift64*: the next pseudo-random 53-bit integer of the stream in rs[0]."""
    x = rs[0]
    x ^= x >> np.uint64(12)
    x ^= x << np.uint64(25)
    x ^= x >> np.uint64(27)
    rs[0] = x
    return np.int64((x * np.uint64(2685821657736338717)) >> np.uint64(11))


@jit
def double_bridge(P, S, W, Q, fs, rs, counters, check):
    """Swap two adjacent segments (a B C d -> a C B d) whose three new legs are all pooled: a random
    target a, one of its candidates as C's first target; configurations of the six ends re-chosen."""
    cand_ptr, cand_idx = P.cand_ptr, P.cand_idx
    tour, pos = S.tour, S.pos
    n1 = len(tour)
    n = n1 - 1
    if n < 3:
        return False
    for _attempt in range(64):
        i = rand(rs) % (n - 1)
        a = tour[i]
        nc = cand_ptr[a + 1] - cand_ptr[a]
        if nc == 0:
            continue
        c1 = cand_idx[cand_ptr[a] + rand(rs) % nc]
        j = pos[c1]
        if j < i + 2:
            continue
        b1, bL = tour[i + 1], tour[j - 1]
        found = -1
        count = 0
        for k in range(j, n + 1):  # C's last target: any that closes both other legs, uniformly
            e1 = find(P, tour[k], b1)
            e2 = find(P, bL, tour[nxt(k, n1)])
            if e1 >= 0 and e2 >= 0:
                count += 1
                if rand(rs) % count == 0:
                    found = k
        if found < 0:
            continue
        k = found
        cL, d = tour[k], tour[nxt(k, n1)]
        f_free(W, S, (a, b1, bL, c1, cL, d))
        f_link(W, a, c1)
        f_link(W, cL, b1)
        f_link(W, bL, d)
        delta = evaluate(P, S, W, np.bool_(False), 0.0, counters)
        if not delta < np.inf:
            continue
        rotate(S, i + 1, j, k)
        commit(P, S, W, Q, fs, delta, counters, check)
        counters[Count.BRIDGE] += 1
        return True
    return False


@jit
def mode_kick(P, S, Q, D, fs, rs, counters, span_max, check):
    """Configuration kick: a random target takes a random configuration and a stretch of the tour around it
    (up to span_max targets) follows, each held at its configuration nearest to its neighbour's; the other
    targets' configurations are then chosen exactly. Moves whole stretches between arm configurations."""
    m = P.m
    tour, pos = S.tour, S.pos
    hold = D.hold
    n1 = len(tour)
    x = 1 + rand(rs) % (n1 - 1)
    hold[x] = rand(rs) % m[x]
    span = rand(rs) % (span_max + 1)
    left = rand(rs) % (span + 1)
    for direction in range(2):
        prev = x
        q = pos[x]
        for _s in range(left if direction == 0 else span - left):
            q = q - 1 if direction == 0 else q + 1
            if (q < 1) | (q >= n1):
                break
            y = tour[q]
            best = np.inf
            arg = 0
            for j in range(m[y]):
                c = edge(P, prev, hold[prev], y, j)
                if c < best:
                    best = c
                    arg = j
            hold[y] = arg
            prev = y
    ok = cluster_opt(P, S, Q, D, fs, counters, 0.0, check, np.bool_(True))
    for q in range(1, n1):
        hold[tour[q]] = -1
    if ok:
        counters[Count.MODE] += 1
    return ok


@jit
def settle(P, S, B, fs, counters, slack):
    """End of a round: a new best is kept, a tour within ``slack`` of the best walked on from, else the
    best restored."""
    fs[0] = tour_cost(P, S)
    if fs[0] < fs[1]:
        counters[Count.IMPROVED] += 1
        fs[1] = fs[0]
        copy_state(S, B)
    elif fs[0] <= fs[1] * (1.0 + slack):
        counters[Count.WALKED] += 1
    else:
        copy_state(B, S)
        fs[0] = fs[1]


@jit
def rounds(P, S, B, W, Q, D, fs, rs, counters, nrounds, mask, mode_permille, span, slack, eps, check):
    """``nrounds`` rounds of the iterated local search: a kick (configuration kick or double bridge), the
    descent, then settle against the best."""
    for _r in range(nrounds):
        if counters[Count.ERROR]:
            return
        counters[Count.ROUNDS] += 1
        if rand(rs) % 1000 < mode_permille:
            kicked = mode_kick(P, S, Q, D, fs, rs, counters, span, check)
        else:
            kicked = double_bridge(P, S, W, Q, fs, rs, counters, check)
        if not kicked:
            counters[Count.NOKICK] += 1
            continue
        descend(P, S, W, Q, D, fs, counters, mask, eps, check)
        settle(P, S, B, fs, counters, slack)
        clear_queue(Q)
