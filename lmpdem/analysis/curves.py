"""Curves against strain and profiles laid out like the paper's figures: global void ratio
(Fig. 7), coordination and contact numbers (15), rotations of chosen grains (18), vortex rotation
(19 d, e), forces along neighbouring chains (21) and the displacement profiles across the
localized zone with their erf fits (22 a-c).  Strains in %, SI inputs."""
from __future__ import annotations

import numpy as np
from scipy.special import erf

from .plots import _plt, _save

LETTERS = "abcdefghij"


def _axes(n=1, width=4.2, height=3.2):
    plt = _plt()
    fig, axes = plt.subplots(1, n, figsize=(width * n, height), squeeze=False)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=8)
    return fig, axes.ravel()


def void_ratio_curve(strain, e, path, word):
    """Fig. 7: global void ratio e against strain."""
    fig, (ax,) = _axes()
    ax.plot(np.asarray(strain) * 100, e, "ko-", ms=3)
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel("void ratio e [-]")
    return _save(fig, path, dpi=100)


def interaction_curves(inter, path, word, existing=None):
    """Fig. 15: a) coordination number, b) number of interactions (bonds and contacts; with
    ``existing``, the snapshots' count as YADE keeps it: intact bonds and touching pairs)."""
    fig, axes = _axes(2)
    for ax, key, label in zip(axes, ("coordination", "interactions"),
                              ("a) coordination number", "b) contact number")):
        ax.plot(inter["strain"] * 100, inter[key], "k-", label="bonds (intact, sliding) + contacts")
        ax.set_xlabel(f"{word} strain [%]")
        ax.set_title(label, fontsize=9)
    if existing is not None:
        axes[1].plot(np.asarray(existing["strain"]) * 100, existing["interactions"], "ro", ms=3,
                     label="existing (YADE): intact bonds + touching pairs")
        axes[1].legend(fontsize=7)
    return _save(fig, path, dpi=100)


def series_curves(strain, values, labels, path, word, ylabel, colors=None):
    """Curves of several quantities against strain (one per column of ``values``): rotations of
    grains 'a', 'b', 'c' (Fig. 18), forces of chains (Fig. 21), vortex rotation (Fig. 19 d, e)."""
    fig, (ax,) = _axes()
    values = np.asarray(values, float).reshape(len(strain), -1)
    for k in range(values.shape[1]):
        ax.plot(np.asarray(strain) * 100, values[:, k], "o-", ms=3, label=labels[k],
                color=None if colors is None else colors[k])
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel(ylabel)
    if len(labels) > 1:
        ax.legend(fontsize=7)
    return _save(fig, path, dpi=100)


def profile_curves(profiles, path):
    """Fig. 22 a-c: displacement along each section (grains as dots, the paper's 5 d50 cells as
    a dashed line) with the erf fit of the grains (solid) and its width."""
    fig, axes = _axes(len(profiles), width=3.4)
    for k, (ax, p) in enumerate(zip(axes, profiles)):
        ax.plot(p["s"] * 1e3, p["u"] * 1e6, ".", color="0.5", ms=4, label="grains")
        ax.plot(p["cell_s"] * 1e3, p["cell_u"] * 1e6, "k--", lw=1, label="5 d50 cells")
        fit = p["fit"]
        xs = np.linspace(p["s"].min(), p["s"].max(), 200)
        model = fit["a"] + fit["b"] * erf((xs - fit["x0"]) / (fit["s"] * np.sqrt(2)))
        ax.plot(xs * 1e3, model * 1e6, "r-", lw=1.5, label="erf fit")
        verdict = "" if fit["localized"] else " (no jump)"
        ax.set_title(f"{LETTERS[k]}) section {'αβγδεζ'[k % 6]}: w = {fit['width'] * 1e3:.2f} mm{verdict}",
                     fontsize=9)
        ax.set_xlabel("section coordinate [mm]")
        ax.set_ylabel("displacement [µm]")
    axes[0].legend(fontsize=7)
    return _save(fig, path, dpi=100)
