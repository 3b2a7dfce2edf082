"""The Mohr-Coulomb failure envelope of a set of confined compressions (``lmpdem study
confinement``): at failure sigma_1 = a + k sigma_3 (compression positive), with
k = (1 + sin phi) / (1 - sin phi) and a = 2 c cos phi / (1 - sin phi) = 2 c sqrt(k), the
strength the envelope gives without confinement; in Mohr's plane the failure circles (centre
(sigma_1 + sigma_3) / 2, radius (sigma_1 - sigma_3) / 2) touch tau = c + sigma tan phi.
``mohr_coulomb`` fits a and k by least squares over the (sigma_3, peak sigma_1) points and
returns c and phi; ``envelope_figure`` draws the points with the fit, the circles with the
envelope, and the post-peak drop of the deviator against sigma_3 (the brittle-ductile
transition: a brittle specimen's deviator falls to the stop rule, a ductile one's holds).
Stresses in Pa, angles in degrees; the figure in MPa.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError


@dataclass(frozen=True)
class Envelope:
    """A fitted Mohr-Coulomb envelope: cohesion c [Pa], friction angle phi [deg], the slope k and
    intercept a [Pa] of sigma_1 against sigma_3, the rms residual of sigma_1 [Pa], the points."""

    cohesion: float
    friction_deg: float
    slope: float
    intercept: float
    rms: float
    n: int

    def sigma_1(self, sigma_3):
        """sigma_1 at failure [Pa] under ``sigma_3`` [Pa] on the envelope."""
        return self.intercept + self.slope * np.asarray(sigma_3, float)

    def tau(self, sigma):
        """The envelope's shear stress [Pa] at normal stress ``sigma`` [Pa] (Mohr's plane)."""
        return self.cohesion + np.asarray(sigma, float) * math.tan(math.radians(self.friction_deg))


def mohr_coulomb(sigma_3, sigma_1) -> Envelope:
    """The envelope through the failure points (``sigma_3``, ``sigma_1``) [Pa], least squares
    in sigma_1; at least two distinct sigma_3 and a slope k > 0."""
    s3, s1 = np.asarray(sigma_3, float), np.asarray(sigma_1, float)
    ok = np.isfinite(s3) & np.isfinite(s1)
    s3, s1 = s3[ok], s1[ok]
    if len(np.unique(s3)) < 2:
        raise ParameterError(f"a Mohr-Coulomb fit needs failure points at two sigma_3 at least, got "
                             f"{len(np.unique(s3))}")
    k, a = np.polyfit(s3, s1, 1)
    if not k > 0:
        raise ParameterError(f"peak sigma_1 falls with sigma_3 (slope {k:.3g}): no Mohr-Coulomb envelope")
    sin_phi = (k - 1.0) / (k + 1.0)
    rms = float(np.sqrt(np.mean((a + k * s3 - s1) ** 2)))
    return Envelope(float(a / (2.0 * math.sqrt(k))), math.degrees(math.asin(sin_phi)), float(k), float(a),
                    rms, int(len(s3)))


def envelope_figure(sigma_3, sigma_1, drops, envelope: Envelope, path: Path, title: str = "") -> Path:
    """The envelope figure (module docstring) of the points (``sigma_3``, ``sigma_1``) [Pa] with
    the post-peak drop of each point's deviator (``drops``: (peak - last) / peak)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s3, s1 = np.asarray(sigma_3, float) / 1e6, np.asarray(sigma_1, float) / 1e6
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(14, 4.2))
    line = np.linspace(0.0, s3.max() * 1.1, 50)
    ax.plot(s3, s1, "o", label="peak sigma_1")
    ax.plot(line, envelope.sigma_1(line * 1e6) / 1e6, "-",
            label=f"sigma_1 = {envelope.intercept / 1e6:.3g} MPa + {envelope.slope:.3g} sigma_3")
    ax.set(xlabel="sigma_3 [MPa]", ylabel="sigma_1 at failure [MPa]", title="A) failure envelope")
    t = np.linspace(0.0, math.pi, 90)
    for a, b in zip(s3, s1):
        bx.plot((a + b) / 2 + (b - a) / 2 * np.cos(t), (b - a) / 2 * np.sin(t), lw=1)
    sig = np.linspace(0.0, s1.max(), 50)
    bx.plot(sig, envelope.tau(sig * 1e6) / 1e6, "k--",
            label=f"c = {envelope.cohesion / 1e6:.3g} MPa, phi = {envelope.friction_deg:.1f} deg")
    bx.set(xlabel="normal stress [MPa]", ylabel="shear stress [MPa]", title="B) Mohr circles at failure")
    bx.set_aspect("equal", adjustable="datalim")
    cx.plot(s3, np.asarray(drops, float) * 100, "s-")
    cx.set(xlabel="sigma_3 [MPa]", ylabel="post-peak drop of the deviator [%]",
           title="C) brittle (large drop) to ductile (small)")
    cx.set_ylim(bottom=0)
    for x in (ax, bx, cx):
        x.grid(alpha=0.3)
    ax.legend(fontsize=8)
    bx.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)
