"""Export of blade sections to OpenFAST BeamDyn's blade input file.

BeamDyn's blade file (OpenFAST documentation, BeamDyn "Blade Input File", and its NREL 5MW
example ``nrel_5mw_blade.inp``) lists, for each station at the non-dimensional position eta
along the blade reference axis (0 at the root, 1 at the tip), the 6x6 sectional stiffness and
then the 6x6 mass matrix in the local blade frame (X_l, Y_l, Z_l), Z_l along the reference
axis. Its order is ours: stiffness (shear X_l, shear Y_l, extension, bending about X_l,
bending about Y_l, torsion), mass (v_X, v_Y, v_Z, w_X, w_Y, w_Z) with the entries
-m Y_cm, m X_cm, m Y_cm, -m X_cm, -i_cp as in our mass matrix (source 003 (53)). So a
section's matrices carry over unchanged when (X_l, Y_l) are the section axes (s1, s2), and turn
with the rigid rotation of the axes otherwise (``turn_deg``: X_l = cos a s1 + sin a s2).
BeamDyn uses SI units.

BeamDyn flags an edgewise stiffness EI_Edg (bending about X_l) and a flapwise one EI_Flp
(about Y_l): with the chord along s1 (as :mod:`crosssections.blade` builds sections) X_l is
normal to the chord for ``turn_deg = 90`` (X_l = s2, Y_l = -s1). Check the sense of the axes
against the blade's reference frame in your BeamDyn model.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from crosssections.analysis.anisotropic import rotation_transform
from crosssections.errors import CrossSectionError, SpecError
from crosssections.lean import dataclass


@dataclass(frozen=True)
class Station:
    """One blade station: eta in [0, 1] along the reference axis, 6x6 stiffness and mass about
    the reference axis (in the section axes)."""

    eta: float
    stiffness: np.ndarray
    mass: np.ndarray


def to_beamdyn_axes(K: np.ndarray, M: np.ndarray, turn_deg: float = 0.0):
    """The matrices in axes turned by ``turn_deg`` about d3 (X_l = cos a s1 + sin a s2)."""
    R = rotation_transform(turn_deg)
    return R @ np.asarray(K) @ R.T, R @ np.asarray(M) @ R.T


def _check(stations: Sequence[Station]) -> None:
    if len(stations) < 2:
        raise SpecError("a BeamDyn blade needs at least two stations (root and tip)")
    etas = [s.eta for s in stations]
    if abs(etas[0]) > 1e-12 or abs(etas[-1] - 1.0) > 1e-12:
        raise SpecError(f"BeamDyn's stations run from eta = 0 (root) to 1 (tip), got "
                        f"{etas[0]:g} .. {etas[-1]:g}")
    if any(b <= a for a, b in zip(etas, etas[1:])):
        raise SpecError("BeamDyn's station positions eta must increase")
    for s in stations:
        for name, A in (("stiffness", s.stiffness), ("mass", s.mass)):
            A = np.asarray(A, dtype=float)
            if A.shape != (6, 6) or not np.all(np.isfinite(A)):
                raise SpecError(f"station eta = {s.eta:g}: the {name} matrix must be a finite 6x6")


def write_blade_file(path: str | Path, stations: Iterable[Station], *, title: str = "",
                     turn_deg: float = 0.0, damping: Sequence[float] | None = None) -> Path:
    """Write a BeamDyn blade input file.

    Args:
        path: the file to write.
        stations: root to tip, eta from 0 to 1.
        title: the header's second line.
        turn_deg: rotation of BeamDyn's (X_l, Y_l) from the section axes (s1, s2).
        damping: the six stiffness-proportional damping coefficients mu1..mu6 (damp_type 1);
            None writes damp_type 0 (no damping).
    """
    st = list(stations)
    _check(st)
    mu = np.zeros(6) if damping is None else np.asarray(damping, dtype=float)
    if mu.shape != (6,):
        raise SpecError("damping takes six coefficients mu1..mu6")

    def mat(A):
        return "\n".join("  " + " ".join(f"{v: .9E}" for v in row) for row in A)

    lines = [
        " ------- BEAMDYN V1.00.* INDIVIDUAL BLADE INPUT FILE --------------------------",
        " " + (title or "Blade properties from crosssections (rodfem)"),
        "------ Blade Parameters --------------------------------------------------------",
        f"{len(st):<23d} station_total    - Number of blade input stations (-)",
        f"{0 if damping is None else 1:<23d} damp_type        - Damping type (switch) "
        "{0: none, 1: stiffness-proportional, 2: modal}",
        "------ Stiffness-Proportional Damping [used only if damp_type=1] ---------------",
        "   mu1        mu2        mu3        mu4        mu5        mu6",
        "   (-)        (-)        (-)        (-)        (-)        (-)",
        " ".join(f"{v:.6E}" for v in mu),
        "------ Modal Damping [used only if damp_type=2] --------------------------------",
        "1                        n_modes    - Number of modal damping coefficients (-)",
        "0.0                      zeta       - Damping coefficients for mode 1 through n_modes",
        "------ Distributed Properties --------------------------------------------------",
    ]
    for s in st:
        K, M = to_beamdyn_axes(s.stiffness, s.mass, turn_deg)
        lines += [f"  {s.eta:.6f}", mat(K), "", mat(M), ""]
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text("\n".join(lines) + "\n")
    return p


def read_blade_file(path: str | Path) -> list[Station]:
    """Read the stations of a BeamDyn blade input file (as written by BeamDyn's examples or
    :func:`write_blade_file`); the matrices in BeamDyn's local axes."""
    text = Path(path).read_text().splitlines()
    try:
        n = int(text[3].split()[0])
        start = next(i for i, l in enumerate(text) if "Distributed Properties" in l
                     or "DISTRIBUTED PROPERTIES" in l) + 1
    except (IndexError, ValueError, StopIteration) as e:
        raise CrossSectionError(f"{path}: not a BeamDyn blade input file") from e
    nums = []
    for l in text[start:]:
        for v in l.split():
            nums.append(float(v))
    per = 1 + 72
    if len(nums) < n * per:
        raise CrossSectionError(f"{path}: {n} stations announced, data for "
                                f"{len(nums) // per}")
    out = []
    for k in range(n):
        blk = nums[k * per:(k + 1) * per]
        out.append(Station(eta=blk[0], stiffness=np.array(blk[1:37]).reshape(6, 6),
                           mass=np.array(blk[37:73]).reshape(6, 6)))
    return out


def stations_from_results(etas: Sequence[float], results: Sequence) -> list[Station]:
    """Stations from section results (:class:`~crosssections.results.SectionResults` or
    :class:`~crosssections.analysis.anisotropic.AnisotropicProperties`) at positions eta."""
    if len(etas) != len(results):
        raise SpecError("one eta per section result")
    return [Station(eta=float(e), stiffness=np.asarray(r.stiffness_matrix),
                    mass=np.asarray(r.mass_matrix)) for e, r in zip(etas, results)]
