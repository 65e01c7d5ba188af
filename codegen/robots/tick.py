"""One call per control tick: several robot kernels as one kernel ``tick`` whose outputs are all of
theirs, derived together, so the generated code evaluates the trig and the forward pass they
share once (CSE across what were separate kernels).

A member is a kernel specification with a prefix for its output names (a frame's identifier for
its pose and Jacobians: ``tool0_H``, ``tool0_J_s``, ``tool0_J_b``; none for a kernel whose output
names are already the robot's own). The inputs are the members' inputs, each name once, in the
order they first appear (q first): a name two members share must have the same type. Any robot
kernel specification can be a member: the gravity and dynamics kernels join the same way.
"""
from __future__ import annotations

from collections.abc import Sequence

from screwgen.derivations.steps import Stepped

from ..model.registry import KernelSpec

#: The tick kernel's name.
TICK_KERNEL = "tick"


def tick_spec(members: Sequence[tuple[str, KernelSpec]], name: str = TICK_KERNEL) -> KernelSpec:
    """The kernel that returns every member's outputs, named ``prefix_output`` (or ``output`` for
    an empty prefix), in the members' order."""
    if not members:
        raise ValueError(f"kernel {name}: no kernels to join")
    inputs: dict[str, object] = {}
    outputs: list[tuple[str, object]] = []
    for prefix, spec in members:
        for arg, shape in spec.inputs:
            if inputs.setdefault(arg, shape) != shape:
                raise ValueError(f"kernel {name}: input {arg} of {spec.name} is {shape!r}, of another member "
                                 f"{inputs[arg]!r}")
        outputs.extend((f"{prefix}_{o}" if prefix else o, s) for o, s in spec.outputs)
    names = list(inputs)

    def tick(*args):
        by_name = dict(zip(names, args))
        values: list = []
        definitions: dict = {}
        stepped = False
        for _, spec in members:
            r = spec.func(*[by_name[a] for a, _ in spec.inputs])
            if hasattr(r, "definitions"):  # derivation steps: the members share them
                stepped = True
                for s, e in r.definitions:
                    if definitions.setdefault(s, e) != e:
                        raise ValueError(f"kernel {name}: two members define the step {s} differently "
                                         "(members must share one tree's steps)")
                r = r.values
            values.extend(r if isinstance(r, tuple) else (r,))
        if stepped:
            return Stepped(tuple(values), tuple(definitions.items()))
        return tuple(values)

    summary = "In one call: " + "; ".join(f"{spec.name} ({', '.join(o for o, _ in spec.outputs)})"
                                         for _, spec in members) + "."
    claims = tuple(dict.fromkeys(c for _, spec in members for c in spec.claims))
    equations = tuple(dict.fromkeys(spec.equation for _, spec in members if spec.equation))
    return KernelSpec(name, tuple(inputs.items()), tuple(outputs), tick, summary, ", ".join(equations), claims)


__all__ = ["TICK_KERNEL", "tick_spec"]
