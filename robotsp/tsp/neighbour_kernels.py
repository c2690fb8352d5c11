"""The compiled inner loops of Step 1's neighbour search (``neighbour_search`` drives them): the
nearest-neighbour walk and the 2-opt + Or-opt local search with its kicks, on (n, d) points and (n, k)
candidate lists, the tour as nodes by position plus the inverse.

``visit``, ``nn_walk``, ``search`` and ``kicks`` are the entry points; ``ahead_of_time`` compiles them into an
extension module at install, so a fresh process need not start numba to run them."""

from __future__ import annotations

import numpy as np
from numba import njit

from .tour_kernels import queue_push, reverse_range


@njit(cache=True, inline="always")
def _d(p, a, b):
    s = 0.0
    for k in range(p.shape[1]):
        t = p[a, k] - p[b, k]
        s += t * t
    return np.sqrt(s)


@njit(cache=True)
def visit(x, visited, tour, filled, unv, where):
    """Append x to the tour and drop it from ``unv``, the compact list of unvisited nodes (swap-remove)."""
    visited[x] = True
    tour[filled] = x
    last = unv[len(unv) - filled - 1]
    unv[where[x]], where[last] = last, where[x]


@njit(cache=True)
def nn_walk(p, nbr, visited, tour, filled, unv, where, scan_below):
    """Extend the partial tour ``tour[:filled]`` step by step to the nearest unvisited point: the first
    unvisited one in the current node's candidate list, else (fewer than ``scan_below`` left) a scan of the
    unvisited. Returns how far the tour got; it stops early when the caller's k-d tree must answer."""
    n = len(tour)
    while filled < n:
        cur = tour[filled - 1]
        nxt = -1
        for j in range(nbr.shape[1]):
            if not visited[nbr[cur, j]]:
                nxt = nbr[cur, j]
                break
        if nxt < 0:
            left = n - filled
            if left >= scan_below:
                return filled
            best = np.inf
            for u in range(left):
                x = unv[u]
                dx = _d(p, cur, x)
                if dx < best or (dx == best and x < nxt):
                    best, nxt = dx, x
        visit(nxt, visited, tour, filled, unv, where)
        filled += 1
    return filled


@njit(cache=True)
def _reverse(tour, pos, start, length, log, state):
    """Reverse the cyclic position range start..start+length-1, logging it for an undo while logging is on."""
    reverse_range(tour, pos, start, length)
    if state[2] >= 0 and length > 1:  # state[2]: entries logged, -1 when not logging
        if state[2] < len(log):
            log[state[2], 0], log[state[2], 1] = start, length
            state[2] += 1
        else:
            state[3] = 1  # overflow: this change can no longer be undone


@njit(cache=True)
def _reverse_path(tour, pos, u, v, log, state):
    """Reverse the tour path from node u forward to node v, or (the same cycle) its complement if shorter."""
    n = len(tour)
    length = (pos[v] - pos[u]) % n + 1
    if 2 * length <= n:
        _reverse(tour, pos, pos[u], length, log, state)
    elif length < n:
        _reverse(tour, pos, (pos[v] + 1) % n, n - length, log, state)


@njit(cache=True, inline="always")
def _push(x, queue, inq, state):
    """Append node x to the circular work queue unless it is already there (state[0] head, state[1] count)."""
    queue_push(queue, inq, state, x)


@njit(cache=True)
def _best_move(p, nbr, tour, pos, a, seg_max, tol):
    """The best improving candidate move that joins node ``a`` to one of its neighbours c.

    Returns (delta, kind, c, cn, i, length): kind 0 none; 1 2-opt adding (a,c),(succ a, succ c); 2 2-opt
    adding (a,c),(pred a, pred c); 3 Or-opt moving the segment of ``length`` nodes at position i (a at one
    end) between c and its tour neighbour cn, with a next to c."""
    n = len(tour)
    k = nbr.shape[1]
    pa = pos[a]
    sa, pra = tour[(pa + 1) % n], tour[(pa - 1) % n]
    d_sa, d_pra = _d(p, a, sa), _d(p, a, pra)
    best, kind, bc, bcn, bi, bl = -tol, 0, -1, -1, -1, 0
    d_ac = np.empty(k)
    d_csc = np.empty(k)
    d_cprc = np.empty(k)
    for jj in range(k):
        c = nbr[a, jj]
        pc = pos[c]
        sc, prc = tour[(pc + 1) % n], tour[(pc - 1) % n]
        dac = _d(p, a, c)
        d_ac[jj], d_csc[jj], d_cprc[jj] = dac, _d(p, c, sc), _d(p, c, prc)
        # each move's delta is (dac + d_new) - d_old1 - d_old2 with d_new >= 0, and rounding is monotone, so
        # where (dac - d_old1) - d_old2 >= best so is the delta: the test skips d_new and nothing else
        if c != sa and sc != a and dac - d_sa - d_csc[jj] < best:
            delta = dac + _d(p, sa, sc) - d_sa - d_csc[jj]
            if delta < best:
                best, kind, bc, bcn = delta, 1, c, sc
        if c != pra and prc != a and dac - d_pra - d_cprc[jj] < best:
            delta = dac + _d(p, pra, prc) - d_pra - d_cprc[jj]
            if delta < best:
                best, kind, bc, bcn = delta, 2, c, prc
    for length in range(1, seg_max + 1):
        if n < length + 3:
            break
        for side in range(2 if length > 1 else 1):
            i = pa if side == 0 else (pa - length + 1) % n  # a first, or a last, in the segment
            j = (i + length - 1) % n
            y = tour[j] if side == 0 else tour[i]
            prev, nxt = tour[(i - 1) % n], tour[(j + 1) % n]
            removal = _d(p, prev, tour[i]) + _d(p, tour[j], nxt) - _d(p, prev, nxt)
            for jj in range(k):
                if d_ac[jj] - max(d_csc[jj], d_cprc[jj]) - removal >= best:
                    continue  # the bound above, for either tour neighbour of c
                c = nbr[a, jj]
                pc = pos[c]
                if (pc - i) % n < length:
                    continue  # c inside the segment
                for side_c in range(2):
                    d_ccn = d_csc[jj] if side_c == 0 else d_cprc[jj]
                    if d_ac[jj] - d_ccn - removal >= best:
                        continue
                    cn = tour[(pc + 1) % n] if side_c == 0 else tour[(pc - 1) % n]
                    if (pos[cn] - i) % n < length:
                        continue
                    delta = d_ac[jj] + _d(p, y, cn) - d_ccn - removal
                    if delta < best:
                        best, kind, bc, bcn, bi, bl = delta, 3, c, cn, i, length
    return best, kind, bc, bcn, bi, bl


@njit(cache=True)
def _apply(p, tour, pos, a, kind, c, cn, i, length, queue, inq, log, state):
    """Carry out a move found by ``_best_move`` and queue the ends of every changed edge."""
    n = len(tour)
    if kind == 1:
        sa, sc = tour[(pos[a] + 1) % n], tour[(pos[c] + 1) % n]
        _reverse_path(tour, pos, sa, c, log, state)
        ends = (a, sa, c, sc, a, a)
    elif kind == 2:
        pra, prc = tour[(pos[a] - 1) % n], tour[(pos[c] - 1) % n]
        _reverse_path(tour, pos, a, prc, log, state)
        ends = (a, pra, c, prc, a, a)
    else:
        j = (i + length - 1) % n
        s, e = tour[i], tour[j]
        prev, nxt = tour[(i - 1) % n], tour[(j + 1) % n]
        y = e if s == a else s
        c_first = tour[(pos[c] + 1) % n] == cn  # the insertion edge runs c -> cn along the tour
        q = pos[c] if c_first else pos[cn]
        forward = (a if c_first else y) == s  # the block must start with s (else with e)
        m1, m2 = (q - j) % n, (i - 1 - q) % n
        if m1 <= m2:  # shift the m1 nodes after the segment back, the segment goes behind them
            _reverse(tour, pos, i, length + m1, log, state)
            _reverse(tour, pos, i, m1, log, state)
            if forward:
                _reverse(tour, pos, (i + m1) % n, length, log, state)
        else:  # shift the m2 nodes before the segment on, the segment goes ahead of them
            st = (q + 1) % n
            _reverse(tour, pos, st, m2 + length, log, state)
            _reverse(tour, pos, (st + length) % n, m2, log, state)
            if forward:
                _reverse(tour, pos, st, length, log, state)
        ends = (prev, nxt, s, e, c, cn)
    for x in ends:
        _push(x, queue, inq, state)


@njit(cache=True)
def search(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, max_pops):
    """Pop dirty nodes and apply each one's best candidate move until the queue is empty or ``max_pops``
    pops are done; returns the total change of tour length (negative: shorter)."""
    n = len(tour)
    change = 0.0
    pops = 0
    while state[1] > 0 and pops < max_pops:
        a = queue[state[0]]
        state[0] = (state[0] + 1) % n
        state[1] -= 1
        inq[a] = False
        pops += 1
        delta, kind, c, cn, i, length = _best_move(p, nbr, tour, pos, a, seg_max, tol)
        if kind != 0:
            _apply(p, tour, pos, a, kind, c, cn, i, length, queue, inq, log, state)
            change += delta
            state[4] += 1  # moves applied
    state[5] += pops
    return change


@njit(cache=True)
def kicks(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, count, max_seg, seed, max_pops):
    """Iterated local search: ``count`` times, swap two adjacent random tour segments of 1..max_seg nodes (a
    double bridge kept local), re-optimise around it, and undo it all unless the tour got shorter.

    Stops early, with the queue left non-empty, if one kick's re-optimisation takes over ``max_pops`` pops."""
    n = len(tour)
    np.random.seed(seed)  # noqa: NPY002 - numba kernels have their own seeded generator
    total = 0.0
    for _ in range(count):
        l1 = np.random.randint(1, max_seg + 1)  # noqa: NPY002
        l2 = np.random.randint(1, max_seg + 1)  # noqa: NPY002
        i = np.random.randint(0, n)  # noqa: NPY002
        b0, b1 = (i + 1) % n, (i + l1) % n
        c0, c1 = (i + l1 + 1) % n, (i + l1 + l2) % n
        a, dn = tour[i], tour[(i + l1 + l2 + 1) % n]
        ta, tb0, tb1, tc0, tc1 = tour[i], tour[b0], tour[b1], tour[c0], tour[c1]
        delta = (
            _d(p, ta, tc0)
            + _d(p, tc1, tb0)
            + _d(p, tb1, dn)
            - _d(p, ta, tb0)
            - _d(p, tb1, tc0)
            - _d(p, tc1, dn)
        )
        state[2], state[3] = 0, 0
        _reverse(tour, pos, b0, l1 + l2, log, state)  # B C -> C' B' -> C B' -> C B
        _reverse(tour, pos, b0, l2, log, state)
        _reverse(tour, pos, (b0 + l2) % n, l1, log, state)
        for x in (a, tb0, tb1, tc0, tc1, dn):
            _push(x, queue, inq, state)
        delta += search(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, max_pops)
        if state[1] > 0:
            state[2] = -1
            return total
        logged = state[2]
        state[2] = -1
        if delta < -tol or state[3] == 1:
            total += delta
        else:  # every change was a reversal: replaying them backwards restores the tour exactly
            for k in range(logged - 1, -1, -1):
                _reverse(tour, pos, log[k, 0], log[k, 1], log, state)
    return total
