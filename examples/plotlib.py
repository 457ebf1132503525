"""Helpers shared by the examples' plot scripts (run them with /usr/bin/python3: numpy)."""
import numpy as np


def read_dump(path, need=("x", "y", "z", "d_u")):
    """Columns (dict name -> array) and box bounds (3x2) of the last snapshot of a LAMMPS text
    dump; stops with a message if a column in `need` is missing."""
    with open(path) as f:
        lines = f.read().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise SystemExit(f"{path}: not a LAMMPS text dump")
    lines = lines[starts[-1]:]
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    kb = next(i for i, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    box = np.array([list(map(float, lines[kb + 1 + d].split()[:2])) for d in range(3)])
    ka = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[ka].split()[2:]
    data = np.loadtxt(lines[ka + 1:ka + 1 + n], ndmin=2)
    for c in need:
        if c not in names:
            raise SystemExit(f"{path}: column {c} missing (has {' '.join(names)})")
    return {c: data[:, k] for k, c in enumerate(names)}, box


def binned_mean(x, v, edges):
    """Mean of v in the bins of x given by edges (NaN where a bin is empty)."""
    idx = np.digitize(x, edges) - 1
    ok = (idx >= 0) & (idx < len(edges) - 1)
    s = np.bincount(idx[ok], weights=v[ok], minlength=len(edges) - 1)
    c = np.bincount(idx[ok], minlength=len(edges) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / c
    m[c == 0] = np.nan
    return m


def read_series(path, cols):
    """Columns (dict name -> array) of a time series written by `fix print ... file` with the
    names `cols` (the first is the time); stops with a message if the column count differs.  The
    set-up of each `run` (and the `run 0` after a halt) prints its step again: only the first
    record of each time is kept."""
    a = np.loadtxt(path, comments="#", ndmin=2)
    if a.shape[1] != len(cols):
        raise SystemExit(f"{path}: expected {len(cols)} columns ({' '.join(cols)}), has {a.shape[1]}")
    _, first = np.unique(a[:, 0], return_index=True)
    a = a[np.sort(first)]
    return {c: a[:, k] for k, c in enumerate(cols)}


def write_lines(lines, out=None):
    """Print the summary lines of an analysis script and, with `out`, write them to that file."""
    text = "\n".join(lines)
    print(text)
    if out:
        with open(out, "w") as f:
            f.write(text + "\n")


def plot_exact(axes, x, exact_at, t, t0, color):
    """The exact solution at the time t of one dump, one curve per panel (exact_at(t)[c] on the
    points x for axes[c]): black for the first dump (t0 is None), dashed in the dump's colour for a
    later dump whose time differs from t0, nothing otherwise.  Returns the reference time t0."""
    if t0 is None or abs(t - t0) > 1e-9 * abs(t0):
        ex = exact_at(t)
        for c, ax in enumerate(axes):
            if t0 is None:
                ax.plot(x, ex[c], color="k", lw=1.2, zorder=3, label=f"exact, t = {t:.4g}")
            else:
                ax.plot(x, ex[c], color=color, lw=0.8, ls="--", zorder=3, label=f"exact, t = {t:.4g}")
    return t if t0 is None else t0


def scatter_particles(axes, x, qs):
    """Every particle's value qs[c] against x in axes[c] (light grey points)."""
    for c, ax in enumerate(axes):
        ax.scatter(x, qs[c], s=1, color="0.6", alpha=0.3, rasterized=True, label="particles")


def label_axes(ax, xlabel, ylabel, fontsize=7):
    """Axis labels and a legend of the given font size."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=fontsize)


def save_png(fig, out):
    """Lay out, write the PNG (110 dpi) and say so."""
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


def map_axes(ax, box):
    """An x-y map over the box (bounds 3x2): limits, equal aspect, axis labels."""
    ax.set_xlim(box[0, 0], box[0, 1])
    ax.set_ylim(box[1, 0], box[1, 1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
