"""Pieces of figures that several pictures share: a section of a 3-D grid drawn as its two
families of lines, and a matplotlib figure saved to PNG."""
from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["draw_section", "save_figure"]


def draw_section(ax, section: np.ndarray, axes: tuple[int, int], title: str) -> None:
    """Both families of grid lines of a (rows, cols, 3) section, projected on two coordinate axes."""
    a, b = axes
    for line in section:
        ax.plot(line[:, a], line[:, b], color="tab:blue", lw=0.7)
    for line in section.transpose(1, 0, 2):
        ax.plot(line[:, a], line[:, b], color="tab:gray", lw=0.7)
    ax.set_title(title, fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("xyz"[a])
    ax.set_ylabel("xyz"[b])


def save_figure(fig, path: str | Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
