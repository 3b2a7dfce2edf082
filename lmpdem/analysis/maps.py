"""Maps of the specimen laid out like the paper's figures (one panel per strain, coordinates in
mm): cracks (Fig. 13), void-ratio changes (16), rotations (17), displacement fluctuations and
vortices (19 a-c), the contact force network (20), the displacement map with its sections (22 A)
and the damaged grains (23).  Inputs are the arrays of the analyses (SI units)."""
from __future__ import annotations

import numpy as np

from .plots import _plt, _save

MM = 1e3
LETTERS = "abcdefghij"


def panels(frames, aspect: float, width: float = 3.2):
    """A figure with one panel per frame (at most 3 a row), each ``width`` inches wide, all on
    the same axes limits."""
    plt = _plt()
    n = len(frames)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, width * aspect * rows + 0.6),
                             squeeze=False, sharex=True, sharey=True)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for k, ax in enumerate(axes.ravel()[:n]):
        if k >= n - cols:
            ax.set_xlabel("x [mm]", fontsize=8)
        if k % cols == 0:
            ax.set_ylabel("y (loading axis) [mm]", fontsize=8)
    return fig, axes.ravel()[:n]


def title(ax, k: int, strain: float, extra: str = "") -> None:
    ax.set_title(f"{LETTERS[k]}) $\\varepsilon$ = {abs(strain) * 100:.3f} %{extra}", fontsize=9)


def discs(ax, x, r, colors, edge="0.55", lw=0.2):
    """Grains as discs (centres (N, 2), radii [m]) drawn in mm, face ``colors``."""
    from matplotlib.collections import EllipseCollection

    col = EllipseCollection(2 * r * MM, 2 * r * MM, 0.0, units="xy", offsets=x * MM,
                            offset_transform=ax.transData, facecolors=colors, edgecolors=edge,
                            linewidths=lw)
    ax.add_collection(col)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.tick_params(labelsize=7)
    return col


def lines(ax, segments, colors, widths):
    """Segments (M, 2, 2) [m] drawn in mm."""
    from matplotlib.collections import LineCollection

    ax.add_collection(LineCollection(segments * MM, colors=colors, linewidths=widths,
                                     capstyle="round"))


def crack_map(frames, faces, modes, path, aspect):
    """Fig. 13: grains and the crack faces of the bonds broken so far (tension red, shear blue)."""
    fig, axes = panels(frames, aspect)
    for k, (ax, f) in enumerate(zip(axes, frames)):
        discs(ax, f.x, f.radius, "0.93", edge="0.7")
        colour = np.where(modes[k] == 1, "red", "blue")
        lines(ax, faces[k], colour, 1.4)
        title(ax, k, f.strain, f"  ({np.sum(modes[k] == 1)} T, {np.sum(modes[k] == 2)} S)")
    return _save(fig, path, dpi=100)


def void_map(maps, path, aspect):
    """Fig. 16: local void-ratio change e - e0 on 5 d50 windows (red increase, pink decrease),
    each panel on its own symmetric scale, saturated at the 99th percentile of |e - e0| (the
    changes grow by orders of magnitude; a grain leaving the boundary would set the scale)."""
    from matplotlib.colors import LinearSegmentedColormap

    cmap = LinearSegmentedColormap.from_list("pink_red", ["#ff5fc8", "white", "#c00000"])
    fig, axes = panels(maps, aspect)
    for k, (ax, (strain, xs, ys, de)) in enumerate(zip(axes, maps)):
        lim = np.nanpercentile(np.abs(de), 99) or 1.0
        im = ax.pcolormesh(xs * MM, ys * MM, de, cmap=cmap, vmin=-lim, vmax=lim, shading="nearest")
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        title(ax, k, strain)
        bar(fig, im, ax, "$e - e_0$ (+: dilatancy)" if k == len(maps) - 1 else "")
    return _save_no_layout(fig, path)


def bar(fig, mappable, ax, label):
    """A colour bar beside one panel."""
    cb = fig.colorbar(mappable, ax=ax, shrink=0.7)
    cb.ax.tick_params(labelsize=6)
    cb.set_label(label, fontsize=8)


def _save_no_layout(fig, path):
    """Save a figure with a shared colour bar (tight_layout would squeeze it)."""
    fig.savefig(path, dpi=100, bbox_inches="tight")
    _plt().close(fig)
    return path


def rotation_map(frames, rotations, path, aspect):
    """Fig. 17: resultant rotation of each grain [deg], darker = larger; each panel black from
    the 99th percentile of its grains held by two or more interactions (loose grains spin)."""
    fig, axes = panels(frames, aspect)
    for k, (ax, f, r) in enumerate(zip(axes, frames, rotations)):
        r = np.degrees(np.abs(r))
        top = np.percentile(r[f.specimen & (f.interactions() >= 2)], 99) or 1.0
        col = discs(ax, f.x, f.radius, None, edge="0.8", lw=0.1)
        col.set_array(r)
        col.set_cmap("Greys")
        col.set_clim(0, top)
        title(ax, k, f.strain)
        bar(fig, col, ax, "|rotation| [deg]" if k == len(frames) - 1 else "")
    return _save_no_layout(fig, path)


def fluctuation_map(frame, x, du, found, path, aspect, d50):
    """Fig. 19 a-c: fluctuation vectors (the 98th percentile drawn d50 long, longer ones
    capped at it), the vortices found (circles of their diameters, the strongest red) and a
    zoom on the strongest."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.5 * min(aspect, 1.4) + 0.4))
    length = np.hypot(du[:, 0], du[:, 1])
    cap = np.percentile(length, 98) or 1.0
    du = du * np.minimum(1.0, cap / np.maximum(length, 1e-300))[:, None]
    scale = cap / (d50 * MM)
    for ax, zoom in zip(axes, (False, True)):
        sel = np.ones(len(x), bool)
        if zoom and found:
            c, rad = found[0]["centre"], 0.5 * found[0]["diameter"]   # the window: 1.5 x the circle
            sel = np.hypot(*(x - c).T) < 1.5 * rad
        ax.quiver(x[sel, 0] * MM, x[sel, 1] * MM, du[sel, 0], du[sel, 1], angles="xy",
                  scale_units="xy", scale=scale, width=0.004 if zoom else 0.0022, color="k")
        for j, v in enumerate(found):
            ax.add_patch(plt.Circle(v["centre"] * MM, 0.5 * v["diameter"] * MM, fill=False,
                                    color="red" if j == 0 else "orange", lw=1.2))
        ax.set_aspect("equal")
        if zoom and found:   # after everything is drawn: the zoom's limits are final
            ax.set_xlim((c[0] - 1.5 * rad) * MM, (c[0] + 1.5 * rad) * MM)
            ax.set_ylim((c[1] - 1.5 * rad) * MM, (c[1] + 1.5 * rad) * MM)
        ax.set_xlabel("x [mm]", fontsize=8)
        ax.set_ylabel("y (loading axis) [mm]", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].set_title(f"a) fluctuations over {frame.window_steps} steps, "
                      f"$\\varepsilon$ = {abs(frame.strain) * 100:.3f} %", fontsize=9)
    if found:
        v = found[0]
        axes[1].set_title(f"b) vortex: d = {v['diameter'] * MM:.1f} mm, "
                          f"rotation {np.degrees(v['rotation']):.3g}$^\\circ$", fontsize=9)
    else:
        axes[1].set_title("b) no vortex found", fontsize=9)
    return _save(fig, path, dpi=100)


def force_map(frames, networks, path, aspect, top=None):
    """Fig. 20: normal forces as lines between centres, width proportional to |F_n| (the
    largest ``top`` [N] 2.5 pt wide, the scale in the first panel's legend), red compression,
    blue tension."""
    from matplotlib.lines import Line2D

    top = top or max(np.abs(f).max(initial=0.0) for _, f in networks) or 1.0
    fig, axes = panels(frames, aspect)
    scale = [Line2D([], [], color="0.3", lw=2.5 * q, label=f"{q * top:.3g} N") for q in (1.0, 0.5, 0.25)]
    axes[0].legend(handles=scale, fontsize=6, loc="upper right", title="|F_n|", title_fontsize=6)
    for k, (ax, fr, (seg, f)) in enumerate(zip(axes, frames, networks)):
        order = np.argsort(np.abs(f))
        lines(ax, seg[order], np.where(f[order] > 0, "red", "blue"), 2.5 * np.abs(f[order]) / top)
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.tick_params(labelsize=7)
        title(ax, k, fr.strain, f"  (max C {f.max(initial=0):.0f} N, T {-f.min(initial=0):.0f} N)")
    return _save(fig, path, dpi=100)


def damage_map(frame, lost, sections, path, aspect):
    """Fig. 23: grains that lost a bond black, the others white; the sections in green."""
    fig, axes = panels([frame], aspect, width=4.5)
    ax = axes[0]
    discs(ax, frame.x, frame.radius, np.where(lost, "black", "white"), edge="0.6")
    section_lines(ax, sections)
    title(ax, 0, frame.strain, f"  ({int(lost.sum())} grains lost bonds)")
    return _save(fig, path, dpi=100)


def section_lines(ax, sections):
    for k, (a, b) in enumerate(sections):
        ax.plot([a[0] * MM, b[0] * MM], [a[1] * MM, b[1] * MM], "-", color="limegreen", lw=1.5)
        ax.annotate("αβγδεζ"[k % 6], b * MM, color="green", fontsize=9)


def displacement_map(frame, u, sections, path, aspect):
    """Fig. 22 A: the displacement |u| of each grain since the start [um], the sections."""
    fig, axes = panels([frame], aspect, width=4.5)
    ax = axes[0]
    col = discs(ax, frame.x, frame.radius, None, edge="none")
    mag = np.hypot(u[:, 0], u[:, 1]) * 1e6
    col.set_array(mag)
    col.set_cmap("viridis")
    col.set_clim(0, np.percentile(mag, 99))       # a loose grain would set the scale
    section_lines(ax, sections)
    title(ax, 0, frame.strain)
    bar(fig, col, ax, "|u| [µm]")
    return _save_no_layout(fig, path)
