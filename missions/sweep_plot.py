"""PNG figures of a sweep's results, as its spec's ``plots`` declare them (matplotlib, Agg)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .sweep import PlotSpec, SweepSpec


def _label(plot: PlotSpec, name: str) -> str:
    return plot.labels.get(name, name)


def plot_sweep(spec: SweepSpec, results: Sequence[dict[str, Any]], out_dir: Path) -> list[Path]:
    """Write every figure of the spec into ``out_dir``; points that failed are left out.

    Lines follow the points in the spec's order (so categories such as vehicle names keep it).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    good = sorted((r for r in results if r["error"] is None), key=lambda r: r["index"])
    written = []
    for plot in spec.plots:
        fig, axes = plt.subplots(
            len(plot.y), 1, figsize=(7.0, 2.8 * len(plot.y) + 0.6), sharex=True, squeeze=False
        )
        groups: dict[Any, list[dict[str, Any]]] = {}
        for r in good:
            groups.setdefault(r["point"].get(plot.series) if plot.series else None, []).append(r)
        for ax, y in zip(axes[:, 0], plot.y, strict=True):
            for key, rows in groups.items():
                xs = [r["point"][plot.x] for r in rows]
                ys = [r["outputs"][y] for r in rows]
                label = None if plot.series is None else f"{_label(plot, plot.series)} = {key}"
                ax.plot(xs, ys, marker="o", markersize=3, label=label)
            ax.set_ylabel(_label(plot, y))
            ax.grid(True, alpha=0.3)
        axes[-1, 0].set_xlabel(_label(plot, plot.x))
        if plot.series is not None:
            axes[0, 0].legend(fontsize=7, ncol=2)
        fig.suptitle(plot.title or spec.title or spec.name, fontsize=10)
        fig.tight_layout()
        path = out_dir / plot.file
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written
