"""A kernel's documentation facts, gathered once from its declaration and lowering; each backend
words them for its language (C says what aliasing allows, NumPy that results are new arrays)."""
from __future__ import annotations

from dataclasses import dataclass

from ..lowering import Lowered


@dataclass(frozen=True)
class ArgDoc:
    name: str
    shape: str  # "3-vector", "4x4 row-major, last row fixed (0 0 0 1)", "scalar"
    fixed_not_read: bool  # an input whose fixed entries the kernel never reads


@dataclass(frozen=True)
class KernelDoc:
    name: str
    summary: str
    equation: str  # chapter equation, e.g. "eq:4.8", or ""
    claims: tuple[str, ...]
    op_count: int  # operations after CSE, as printed
    inputs: tuple[ArgDoc, ...]
    outputs: tuple[ArgDoc, ...]

    def facts(self) -> list[str]:
        """The facts as plain lines, without the summary: chapter, claims, operations, shapes."""
        lines = []
        if self.equation:
            lines.append(f"Chapter: {self.equation}.")
        if self.claims:
            lines.append(f"Rests on claims: {', '.join(self.claims)}.")
        lines.append(f"Operations after CSE: {self.op_count}.")
        for a in self.inputs:
            lines.append(f"in  {a.name}: {a.shape}" + (" (fixed entries not read)" if a.fixed_not_read else ""))
        for a in self.outputs:
            lines.append(f"out {a.name}: {a.shape}")
        return lines


def shape_text(shape) -> str:
    if getattr(shape, "text", None):  # a shape that describes itself (a robot's stack of poses)
        return shape.text
    if shape.scalar:
        return "scalar"
    if shape.vector:
        return f"{shape.rows}-vector"
    text = f"{shape.rows}x{shape.cols} row-major"
    if shape.fixed:
        text += f", last row fixed ({' '.join(str(v) for _, _, v in shape.fixed)})"
    return text


def kernel_doc(low: Lowered) -> KernelDoc:
    k = low.kernel
    return KernelDoc(
        k.name, k.summary, k.equation, tuple(k.claims), low.op_count,
        tuple(ArgDoc(a.name, shape_text(a.shape), bool(a.shape.fixed)) for a, _ in low.inputs),
        tuple(ArgDoc(a.name, shape_text(a.shape), False) for a, _ in low.outputs))
