"""The surface spacings that C-, O- and H-grids around an airfoil default to for n surface points
(chords): at the leading edge ``usual_le_spacing``, at the trailing edge section.usual_te_spacing
(where a te_growth ramp hands over to the tanh); and the note for a te_growth given that has
nothing to grade."""
from __future__ import annotations

from .section import Airfoil

__all__ = ["usual_le_spacing", "unramped_note"]


def usual_le_spacing(n: int, airfoil: Airfoil) -> float:
    """A leading-edge spacing (chords) that suits n surface points: about a fifth of uniform, and at
    most 0.6 nose radii, so that the surface turns by at most ~35 degrees per point at the nose. At
    0.4 / n a thin section's nose was a corner: NACA 0004 on 120 points turned by 74 degrees there
    (more than the 60 that leaves a point out of the elliptic wall control) and its elliptic O-grid
    folded at the nose; 0012 keeps 0.4 / n down to n = 42."""
    return min(0.4 / n, 0.6 * airfoil.nose_radius / airfoil.chord)


def unramped_note(notes: list[str], te_growth, te_spacing: float, blend_spacing: float) -> None:
    """A te_growth the user gave that grades nothing: the TE spacing is not below the blend spacing."""
    if te_growth is not None and te_spacing >= blend_spacing:
        notes.append(f"te_growth {te_growth:g} has no effect: the trailing-edge spacing {te_spacing:.3g} chords is not "
                     f"below the usual one it would grow to ({blend_spacing:.3g}); give a smaller te_spacing")
