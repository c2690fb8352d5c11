"""Tour kernels shared by Step 1's neighbour search and RoboTSP+'s GTSP search: a tour held as nodes by
position plus the inverse (node -> position), reversed in place over cyclic position ranges, and a FIFO work
queue of nodes with in-queue flags (don't-look bits)."""

from __future__ import annotations

import numba

_inline = numba.njit(cache=True, nogil=True, inline="always")


@_inline
def reverse_range(tour, pos, start, length):
    """Reverse the cyclic position range start .. start+length-1 of ``tour``, keeping ``pos`` its inverse."""
    n = len(tour)
    i = start
    if start + length <= n:  # no wrap: a plain loop, which the compiler keeps tight
        j = start + length - 1
        while i < j:
            a, b = tour[i], tour[j]
            tour[i], tour[j] = b, a
            pos[b], pos[a] = i, j
            i += 1
            j -= 1
        return
    j = (start + length - 1) % n
    for _ in range(length // 2):
        a, b = tour[i], tour[j]
        tour[i], tour[j] = b, a
        pos[b], pos[a] = i, j
        i = i + 1 if i + 1 < n else 0
        j = j - 1 if j > 0 else n - 1


@_inline
def queue_push(queue, inq, state, x):
    """Append node x to the circular queue unless it is queued already (state[0] head, state[1] count)."""
    if not inq[x]:
        queue[(state[0] + state[1]) % len(queue)] = x
        state[1] += 1
        inq[x] = True


@_inline
def queue_pop(queue, inq, state):
    """Take the node at the head of the queue (which must not be empty)."""
    x = queue[state[0]]
    state[0] = (state[0] + 1) % len(queue)
    state[1] -= 1
    inq[x] = False
    return x
