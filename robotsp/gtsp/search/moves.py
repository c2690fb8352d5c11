"""The local-search moves (2-opt, Or-opt of 1–3 targets in either direction, swap) around one target, each
costed with the configurations of the targets it touches re-chosen: the freed targets form runs between
fixed neighbours, and each run's configurations are a small layered shortest path."""

from __future__ import annotations

import enum
from typing import NamedTuple

import numpy as np

from .tour import (
    Count,
    block_cost,
    find,
    inline,
    jit,
    move_segment,
    nxt,
    prv,
    push,
    refresh,
    reverse_path,
    verify,
)


class Move(enum.IntFlag):
    """The local-search move types (flags, so that a search can be restricted to some of them)."""

    TWO_OPT = 1
    OR_OPT = 2
    SWAP = 4


ALL_MOVES = Move.TWO_OPT | Move.OR_OPT | Move.SWAP

#: mask bits as the kernel reads them; GAIN turns on the gain criterion on candidate lists
TWO_OPT, OR_OPT, SWAP, GAIN = int(Move.TWO_OPT), int(Move.OR_OPT), int(Move.SWAP), 8

MAX_FREED = 8  # a move frees at most 6 targets; slots 6 and 7 take the helpers' discarded writes
SCRATCH = 7


class MoveWork(NamedTuple):
    """Scratch space of one move: the freed targets F, their new neighbours and configurations, the layered
    shortest path's arrays, one run of consecutive freed targets, and each id's place in F."""

    fid: np.ndarray  # the freed targets
    fp: np.ndarray  # their new predecessors
    fn: np.ndarray  # their new successors
    fc: np.ndarray  # their new configurations
    v: np.ndarray  # layered shortest path: best costs into a layer
    v2: np.ndarray  # ... and into the next
    back: np.ndarray  # ... and the argmins
    run: np.ndarray  # one run of consecutive freed targets
    count: np.ndarray  # count[0]: how many targets are freed
    runk: np.ndarray  # the run's indices into F
    mark: np.ndarray  # F index + 1 per id, 0 if not freed


def new_work(n1: int, mmax: int) -> MoveWork:
    f = MAX_FREED
    z = np.zeros
    return MoveWork(
        z(f, np.int64), z(f, np.int64), z(f, np.int64), z(f, np.int64), z(mmax), z(mmax),
        z((f, mmax), np.int64), z(f, np.int64), z(4, np.int64), z(f, np.int64), z(n1, np.int64),
    )  # fmt: skip


@inline
def f_index(W, x):
    """Index of x in the free set F, or -1."""
    return W.mark[x] - 1


@inline
def f_reset(W):
    Fid, count, mark = W.fid, W.count, W.mark
    for k in range(count[0]):
        mark[Fid[k]] = 0
    count[0] = 0


@inline
def f_add(W, S, x):
    """Free target x (its configuration will be re-chosen; home never is); its new neighbours start as
    its current ones."""
    tour, pos = S.tour, S.pos
    mark = W.mark
    n1 = len(tour)
    k = W.count[0]
    p = pos[x]
    new = (x != 0) & (mark[x] == 0)
    W.fid[k] = x
    W.fp[k] = tour[p - 1 if p > 0 else n1 - 1]
    W.fn[k] = tour[p + 1 if p + 1 < n1 else 0]
    mark[x] = k + 1 if new else mark[x]
    W.count[0] = k + 1 if new else k


@inline
def f_free(W, S, xs):
    """The free set F becomes the targets xs (a tuple), each with its current neighbours."""
    f_reset(W)
    for x in xs:
        f_add(W, S, x)


@inline
def f_link(W, u, v):
    """In the new tour, v follows u."""
    ku, kv = W.mark[u] - 1, W.mark[v] - 1
    W.fn[ku if ku >= 0 else SCRATCH] = v
    W.fp[kv if kv >= 0 else SCRATCH] = u


@inline
def f_set_next(W, u, v):
    k = W.mark[u] - 1
    W.fn[k if k >= 0 else SCRATCH] = v


@inline
def f_set_prev(W, u, v):
    k = W.mark[u] - 1
    W.fp[k if k >= 0 else SCRATCH] = v


@inline
def best_into(pool, m, off, a, v, b, jb):
    """The best cost into b's configuration jb over a's configurations (v: the best costs into them), and
    the configuration of a it comes from (the first of equals)."""
    best = np.inf
    arg = 0
    for ja in range(m[a]):
        t = v[ja] + block_cost(pool, m, off, a, ja, b, jb)
        if t < best:
            best = t
            arg = ja
    return best, arg


@inline
def relax(pool, m, off, a, b, v, v2, back, s, h):
    """One layer of a layered shortest path: v (best costs into a's configurations) becomes the best costs
    into b's, their argmins in back[s]; with h >= 0 only b's configuration h stays reachable."""
    for jb in range(m[b]):
        best, arg = best_into(pool, m, off, a, v, b, jb)
        v2[jb] = best if (h < 0) | (h == jb) else np.inf
        back[s, jb] = arg
    for jb in range(m[b]):
        v[jb] = v2[jb]


@jit
def chain(P, W, x0, c0, xe, ce, nrun):
    """Best configurations of the freed run W.run[:nrun] between the fixed (x0, c0) and (xe, ce): a
    layered shortest path. Writes them to W.fc and returns its cost (inf if a leg is not pooled)."""
    m, nb_off, pool = P.m, P.nb_off, P.pool
    Fc, v, v2, back, run, runk = W.fc, W.v, W.v2, W.back, W.run, W.runk
    r0 = run[0]
    e = find(P, x0, r0)
    if e < 0:
        return np.inf
    off = nb_off[e]
    for j in range(m[r0]):
        v[j] = block_cost(pool, m, off, x0, c0, r0, j)
    for s in range(1, nrun):
        a, b = run[s - 1], run[s]
        e = find(P, a, b)
        if e < 0:
            return np.inf
        relax(pool, m, nb_off[e], a, b, v, v2, back, s, -1)
    rl = run[nrun - 1]
    e = find(P, rl, xe)
    if e < 0:
        return np.inf
    best, arg = best_into(pool, m, nb_off[e], rl, v, xe, ce)
    if not best < np.inf:
        return np.inf
    j = arg
    for s in range(nrun - 1, -1, -1):
        Fc[runk[s]] = j
        if s > 0:
            j = back[s, j]
    return best


@jit
def evaluate(P, S, W, use_lb, eps, counters):
    """Cost change of the move given by the free set F and its new neighbours, with the freed targets'
    configurations re-chosen optimally (left in W.fc); inf if it needs an unpooled pair or, with
    ``use_lb``, if a lower bound proves that it cannot gain more than eps."""
    m, nb_off, nb_lb, pool = P.m, P.nb_off, P.nb_lb, P.pool
    tour, pos, cfg, E = S.tour, S.pos, S.cfg, S.leg
    Fid, Fp, Fn, run, runk = W.fid, W.fp, W.fn, W.run, W.runk
    n1 = len(tour)
    nF = W.count[0]
    old = 0.0  # the current legs at the freed targets
    for k in range(nF):
        i = pos[Fid[k]]
        old += E[prv(i, n1)]
        if f_index(W, tour[nxt(i, n1)]) < 0:
            old += E[i]
    if use_lb:
        # block minima of every new leg at the freed targets ...
        lb = 0.0
        for k in range(nF):
            f = Fid[k]
            e = find(P, Fp[k], f)
            if e < 0:
                return np.inf
            lb += nb_lb[e]
            if f_index(W, Fn[k]) < 0:
                e = find(P, f, Fn[k])
                if e < 0:
                    return np.inf
                lb += nb_lb[e]
        if lb >= old - eps:
            return np.inf
        # ... and a leg from a fixed neighbour costs at least the minimum over the freed target's layer
        for k in range(nF):
            f = Fid[k]
            for side in range(2):
                x = Fp[k] if side == 0 else Fn[k]
                if f_index(W, x) >= 0:
                    continue
                e = find(P, x, f)
                off = nb_off[e]
                best = np.inf
                for j in range(m[f]):
                    best = min(best, block_cost(pool, m, off, x, cfg[x], f, j))
                lb += best - nb_lb[e]
        if lb >= old - eps:
            return np.inf
    counters[Count.DP] += 1
    new = 0.0
    seen = 0
    for k in range(nF):  # each run of consecutive freed targets, between two fixed ones
        x0 = Fp[k]
        if f_index(W, x0) >= 0:
            continue
        nrun = 0
        kk = k
        while kk >= 0 and nrun < nF:
            run[nrun] = Fid[kk]
            runk[nrun] = kk
            nrun += 1
            kk = f_index(W, Fn[kk])
        if kk >= 0:  # neighbours that do not form a path: cannot happen for a valid move
            return np.inf
        xe = Fn[runk[nrun - 1]]
        c = chain(P, W, x0, cfg[x0], xe, cfg[xe], nrun)
        if not c < np.inf:
            return np.inf
        new += c
        seen += nrun
    if seen != nF:
        return np.inf
    return new - old


@inline
def evaluate_move(P, S, W, eps, counters):
    """``evaluate`` of a local-search move (lower bound on, counted as one evaluation)."""
    counters[Count.EVALS] += 1
    return evaluate(P, S, W, np.bool_(True), eps, counters)


@jit
def commit(P, S, W, Q, fs, delta, counters, check):
    """Adopt W.fc as the freed targets' configurations (the permutation is already applied), update the
    leg costs at them and queue them and their neighbours."""
    pos, cfg = S.pos, S.cfg
    n1 = len(pos)
    Fid, Fp, Fn, Fc, nF = W.fid, W.fp, W.fn, W.fc, W.count[0]
    for k in range(nF):
        cfg[Fid[k]] = Fc[k]
    for k in range(nF):
        refresh(P, S, pos[Fid[k]])
        refresh(P, S, prv(pos[Fid[k]], n1))
        push(Q, Fid[k])
        push(Q, Fp[k])
        push(Q, Fn[k])
    fs[0] += delta
    if check:
        verify(P, S, fs, counters, 1e-9)


@jit
def try_target(t, P, S, W, Q, fs, counters, mask, eps, check):
    """The first improving move that makes target t adjacent to one of its candidates, applied; True if
    there was one: 2-opt (either side), Or-opt of the segment of 1–3 targets starting (side 0) or ending
    (side 1) at t moved next to c, swap of t with c's neighbour. One kernel: split into calls, numba's
    reference counting of the array arguments costs more than the moves."""
    cand_ptr, cand_idx, nb_lb = P.cand_ptr, P.cand_idx, P.nb_lb
    tour, pos, E = S.tour, S.pos, S.leg
    n1 = len(tour)
    n = n1 - 1
    ci = cand_ptr[t] - 1
    last = cand_ptr[t + 1] - 1
    while ci < last:
        ci += 1
        c = cand_idx[ci]
        i, j = pos[t], pos[c]
        if mask & GAIN:
            if c != 0:
                if nb_lb[find(P, t, c)] >= max(E[prv(i, n1)], E[i]):
                    ci = last - 1 if cand_idx[last] == 0 else last  # candidates are sorted: skip to home
                    continue
        pt, st = tour[prv(i, n1)], tour[nxt(i, n1)]
        pc, sc = tour[prv(j, n1)], tour[nxt(j, n1)]
        if mask & TWO_OPT:
            # new legs (t, c), (st, sc): reverse the path st .. c
            if st != c and sc != t:
                f_free(W, S, (t, st, c, sc))
                f_set_next(W, c, pc)
                f_set_prev(W, st, tour[nxt(pos[st], n1)])
                f_link(W, t, c)
                f_link(W, st, sc)
                d = evaluate_move(P, S, W, eps, counters)
                if d < -eps:
                    reverse_path(S, nxt(i, n1), j)
                    commit(P, S, W, Q, fs, d, counters, check)
                    counters[Count.TWO_OPT] += 1
                    return True
            # new legs (pt, pc), (t, c): reverse the path t .. pc
            if pt != c and pc != t:
                f_free(W, S, (t, pt, c, pc))
                f_set_next(W, pc, tour[prv(pos[pc], n1)])
                f_set_prev(W, t, st)
                f_link(W, pt, pc)
                f_link(W, t, c)
                d = evaluate_move(P, S, W, eps, counters)
                if d < -eps:
                    reverse_path(S, i, prv(j, n1))
                    commit(P, S, W, Q, fs, d, counters, check)
                    counters[Count.TWO_OPT] += 1
                    return True
        if mask & OR_OPT:
            for L in range(1, 4):
                for side in range(2):
                    if side == 1 and L == 1:
                        continue
                    p = i if side == 0 else i - L + 1
                    e = p + L - 1
                    if p < 1 or e > n or (p <= j <= e):
                        continue
                    s1, sL = tour[p], tour[e]
                    Pp, Nn = tour[p - 1], tour[nxt(e, n1)]
                    for place in range(2):  # c just before t (place 0) or just after it (place 1)
                        rev = (side == 0) == (place == 1)
                        X = c if place == 0 else pc
                        x = pos[X]
                        if (p <= x <= e) or X == Pp:
                            continue
                        Y = tour[nxt(x, n1)]
                        f_free(W, S, (Pp, Nn, X, Y, s1, sL))
                        if rev:
                            if L > 1:
                                f_set_next(W, sL, tour[e - 1])
                                f_set_prev(W, s1, tour[p + 1])
                            f_link(W, Pp, Nn)
                            f_link(W, X, sL)
                            f_link(W, s1, Y)
                        else:
                            f_link(W, Pp, Nn)
                            f_link(W, X, s1)
                            f_link(W, sL, Y)
                        d = evaluate_move(P, S, W, eps, counters)
                        if d < -eps:
                            move_segment(S, p, L, x, rev)
                            commit(P, S, W, Q, fs, d, counters, check)
                            counters[Count.OR_OPT] += 1
                            return True
        if mask & SWAP:
            for side in range(2):
                v = sc if side == 0 else pc
                if v == 0 or v == t or v == st or v == pt:
                    continue
                k = pos[v]
                pv, sv = tour[prv(k, n1)], tour[nxt(k, n1)]
                f_free(W, S, (pt, t, st, pv, v, sv))
                f_link(W, pt, v)
                f_link(W, v, st)
                f_link(W, pv, t)
                f_link(W, t, sv)
                d = evaluate_move(P, S, W, eps, counters)
                if d < -eps:
                    tour[i], tour[k] = v, t
                    pos[v], pos[t] = i, k
                    commit(P, S, W, Q, fs, d, counters, check)
                    counters[Count.SWAP] += 1
                    return True
    return False
