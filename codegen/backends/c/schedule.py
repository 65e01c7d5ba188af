"""The order of a kernel's statements in C: few values live at once.

The lowering gives the temporaries in an order of its own (a chain's poses from the root, then its
Jacobians' columns from the frame's side, then the output entries in output order); a compiler at
-O2 keeps that order for the most part (gcc does not reorder statements before register allocation
on x86), so a value computed early and read at the end is kept in a register or spilled to the
stack for the whole function. A robot's pose and Jacobians read most of the chain's rotations again
at the end, and spilled about a quarter of their entries.

:func:`statement_order` reorders the outermost block by a greedy list schedule: of the statements
whose operands are all computed, the one that ends the most live values net of the values it starts
comes first, ties in the given order. Only the order of whole statements changes: every statement
computes the same value from the same operands (the order of evaluation inside it is the lowering's),
so the results are bit for bit those of the given order. A branch (one regime's block,
:mod:`.regimes`) moves as one statement.
"""
from __future__ import annotations

import heapq

from .regimes import Block, Branch


def statement_order(top: Block, outputs: set, inputs: set) -> Block:
    """``top``'s items in the schedule's order (module docstring). ``outputs``: the locals that are
    output entries (each stored right after it is computed: it starts no live value); ``inputs``:
    the input entries' symbols (values live from the start)."""
    items = top.items
    n = len(items)
    defs, reads = [], []
    for item in items:
        if isinstance(item, Branch):
            defs.append(tuple(s for s, _ in item.declared))
            reads.append(branch_symbols(item))
        else:
            defs.append((item.symbol,))
            reads.append(item.expr.free_symbols)
    where = {s: i for i, d in enumerate(defs) for s in d}
    values = set(where) | set(inputs)
    ops = [tuple(s for s in r if s in values and where.get(s) != i) for i, r in enumerate(reads)]
    readers: dict = {}
    users: list[list[int]] = [[] for _ in range(n)]
    waiting = [0] * n  # operands not yet computed
    for i, o in enumerate(ops):
        for s in o:
            readers.setdefault(s, []).append(i)
            if s in where:
                users[where[s]].append(i)
                waiting[i] += 1
    remaining = {s: len(r) for s, r in readers.items()}  # unscheduled readers
    starts = [sum(1 for s in d if s not in outputs and s in readers) for d in defs]
    done = [False] * n

    def key(i: int) -> tuple[int, int]:
        return (starts[i] - sum(1 for s in ops[i] if remaining[s] == 1), i)

    heap = [key(i) for i in range(n) if waiting[i] == 0]
    heapq.heapify(heap)
    order = []
    while heap:
        k = heapq.heappop(heap)
        i = k[1]
        if done[i] or k != key(i):  # stale: its score rose since (a value it reads has one reader left)
            continue
        done[i] = True
        order.append(items[i])
        for s in ops[i]:
            remaining[s] -= 1
            if remaining[s] == 1:
                for j in readers[s]:
                    if not done[j] and waiting[j] == 0:
                        heapq.heappush(heap, key(j))
        for j in users[i]:
            waiting[j] -= 1
            if waiting[j] == 0:
                heapq.heappush(heap, key(j))
    if len(order) != n:
        raise RuntimeError("statement_order: the statements' dependencies have a cycle")
    return Block(tuple(order))


def branch_symbols(branch: Branch) -> set:
    """The free symbols of everything ``branch`` computes (its conditions and statements, at any depth)."""
    out: set = set()
    stack = [branch]
    while stack:
        b = stack.pop()
        out |= b.cond.free_symbols
        for block in (b.then, b.orelse):
            for item in block.items:
                if isinstance(item, Branch):
                    stack.append(item)
                else:
                    out |= item.expr.free_symbols
    return out


__all__ = ["statement_order", "branch_symbols"]
