"""Plots of the paper V studies of the knuckle crane (seed 000 paper V,
Figs. 7, 9, 10) from the batch results:

    cranesim run knuckle-frequency-map --out kfm.parquet
    cranesim run knuckle-ramp-bandwidth --out krb.parquet
    python3 examples/knuckle_paper5.py kfm.parquet krb.parquet [OUTDIR]

Writes frequency_map.svg, ramp_error.svg and max_error.svg to OUTDIR
(default: the current directory) and prints the tables behind them.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import polars as pl

# The crane's frequency at the study's start pose (dominant_frequency_p3 of
# the nominal crane, 1.08 Hz): the reference w_hm of paper V §4 [rad/s].
W_HM = 6.8


def frequency_map(path: Path, out: Path) -> None:
    t = pl.read_parquet(path).filter(pl.col("status") == "ok")
    grid = t.pivot(values="dominant_frequency_p3", index="cycle.inner_stroke", on="cycle.intermediate_stroke").sort(
        "cycle.inner_stroke"
    )
    print("dominant frequency [Hz]: rows cylinder 1 stroke [m], columns cylinders 2 = 3 stroke [m]")
    print(grid)
    x1 = grid["cycle.inner_stroke"].to_list()
    cols = [c for c in grid.columns if c != "cycle.inner_stroke"]
    x23 = [float(c) for c in cols]
    z = [[grid[c][i] for c in cols] for i in range(len(x1))]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    m = ax.pcolormesh(x23, x1, z, shading="nearest", cmap="viridis")
    cs = ax.contour(x23, x1, z, colors="white", linewidths=0.8)
    ax.clabel(cs, fmt="%.2f Hz", fontsize=8)
    fig.colorbar(m, ax=ax, label="dominant frequency [Hz]")
    ax.set_xlabel("stroke of cylinders 2 = 3 [m]")
    ax.set_ylabel("stroke of cylinder 1 [m]")
    ax.set_title("Knuckle crane natural frequency (paper V Fig. 7: 0.65-1.9 Hz)")
    fig.tight_layout()
    fig.savefig(out / "frequency_map.svg")


def ramp_bandwidth(path: Path, out: Path) -> None:
    t = (
        pl.read_parquet(path)
        .filter(pl.col("status") == "ok")
        .with_columns(
            (pl.col("cycle.ramp_time") * W_HM).alias("tr_whm"),
            (pl.col("outer.dcv.spool.natural_frequency") / W_HM).round(1).alias("wv_whm"),
        )
        .sort("tr_whm")
    )
    for metric, label, name, scale in [
        ("ramp_error_relative", "relative error at the end of the ramp [-]", "ramp_error.svg", 1.0),
        ("max_tracking_error", "maximum position error [mm]", "max_error.svg", 1e3),
    ]:
        print(metric)
        print(t.pivot(values=metric, index="tr_whm", on="wv_whm").sort("tr_whm"))
        fig, ax = plt.subplots(figsize=(6, 4))
        for wv, g in t.group_by("wv_whm", maintain_order=True):
            ax.plot(g["tr_whm"], g[metric] * scale, marker="o", label=f"w_v/w_hm = {wv[0]:g}")
        ax.set_xlabel("t_r w_hm [-]")
        ax.set_ylabel(label)
        ax.axvline(6.0, color="grey", linestyle=":", label="paper V eq. 16: t_r w_hm = 6")
        ax.legend()
        ax.set_title(f"1 m extension of cylinder 3, feedforward only ({metric})")
        fig.tight_layout()
        fig.savefig(out / name)


def main() -> None:
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[3]) if len(sys.argv) > 3 else Path(".")
    out.mkdir(parents=True, exist_ok=True)
    frequency_map(Path(sys.argv[1]), out)
    ramp_bandwidth(Path(sys.argv[2]), out)
    print(f"wrote {out}/frequency_map.svg, ramp_error.svg, max_error.svg")


if __name__ == "__main__":
    main()
