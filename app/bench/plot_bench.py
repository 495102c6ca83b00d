#!/usr/bin/env python3
"""Draws the plots a `hgrid bench` suite declared in its JSON report.

usage: plot_bench.py DIR/SUITE.json

Each entry of the report's "plots" names a PNG file and how to draw it from
the report's rows: y against x, one line (or bar group) per distinct value of
the "series" keys, only the rows matching "where", and one panel per value
of "panel"; or, for kind "stack", the "stack" panels one above the other
over a shared x (a run's figures over time, as the soak draws them). The C++ side decides what to plot; this script only draws it, in
the plain style of the paper's figures.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def matches(row, where):
    return all(row.get(key) == value for key, value in where.items())


def distinct(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def series_name(row, keys):
    """A line's label: text values as they are, numbers as key=value."""
    return ", ".join(f"{row.get(k)}" if isinstance(row.get(k), str) else f"{k}={row.get(k)}" for k in keys)


def draw_panel(ax, rows, plot):
    keys = plot.get("series") or []
    groups = distinct(series_name(r, keys) for r in rows) if keys else [""]
    kind = plot.get("kind", "line")
    if kind == "bar":
        categories = distinct(r[plot["x"]] for r in rows)
        width = 0.8 / max(1, len(groups))
        for g, name in enumerate(groups):
            heights = []
            for c in categories:
                ys = [r[plot["y"]] for r in rows if r[plot["x"]] == c and (not keys or series_name(r, keys) == name)]
                heights.append(ys[0] if ys else 0.0)
            positions = [i + (g - (len(groups) - 1) / 2) * width for i in range(len(categories))]
            ax.bar(positions, heights, width, label=name or None)
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels([str(c) for c in categories], rotation=30 if len(categories) > 6 else 0)
    else:
        for name in groups:
            points = sorted(
                (r[plot["x"]], r[plot["y"]])
                for r in rows
                if (not keys or series_name(r, keys) == name) and r.get(plot["x"]) is not None
                and r.get(plot["y"]) is not None
            )
            if not points:
                continue
            xs, ys = zip(*points)
            style = "o" if kind == "scatter" else "o-"
            ax.plot(xs, ys, style, markersize=3, linewidth=1.2, label=name or None)
    draw_marks(ax, plot, labelled=True)
    if plot.get("logx"):
        ax.set_xscale("log")
    if plot.get("logy"):
        ax.set_yscale("log")
    ax.set_xlabel(plot.get("xlabel") or plot["x"])
    ax.set_ylabel(plot.get("ylabel") or plot["y"])
    ax.grid(True, which="both", linewidth=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def draw_marks(ax, plot, labelled):
    for i, mark in enumerate(plot.get("xmarks") or []):
        ax.axvline(mark, color="grey", linestyle="--", linewidth=1,
                   label=(plot.get("xmarks_label") or None) if i == 0 and labelled else None)


def draw_stack(rows, plot, out_dir):
    """One panel per entry of "stack", sharing x; a line per key of a panel."""
    panels = plot.get("stack") or []
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 2.4 * len(panels)), sharex=True, squeeze=False)
    for i, panel in enumerate(panels):
        ax = axes[i][0]
        for key in panel["keys"]:
            points = sorted((r[plot["x"]], r[key]) for r in rows
                            if r.get(plot["x"]) is not None and r.get(key) is not None)
            if points:
                xs, ys = zip(*points)
                ax.plot(xs, ys, "o-", markersize=2, linewidth=1.2, label=key)
        draw_marks(ax, plot, labelled=i == 0)
        if panel.get("logy"):
            ax.set_yscale("log")
        ax.set_ylabel(panel.get("ylabel") or ", ".join(panel["keys"]), fontsize=8)
        ax.grid(True, which="both", linewidth=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    axes[-1][0].set_xlabel(plot.get("xlabel") or plot["x"])
    fig.suptitle(plot.get("title", ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, plot["file"]), dpi=110)
    plt.close(fig)


def draw(report, plot, out_dir):
    rows = [r for r in report["rows"] if matches(r, plot.get("where") or {})]
    if plot.get("kind") == "stack":
        draw_stack(rows, plot, out_dir)
        return
    panel_key = plot.get("panel")
    panels = distinct(r.get(panel_key) for r in rows) if panel_key else [None]
    if not panels:
        panels = [None]
    columns = min(len(panels), 3)
    lines = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(lines, columns, figsize=(4.6 * columns, 3.6 * lines), squeeze=False)
    for i, value in enumerate(panels):
        ax = axes[i // columns][i % columns]
        panel_rows = [r for r in rows if not panel_key or r.get(panel_key) == value]
        draw_panel(ax, panel_rows, plot)
        if panel_key:
            ax.set_title(f"{value}", fontsize=9)
    for j in range(len(panels), lines * columns):
        axes[j // columns][j % columns].axis("off")
    fig.suptitle(plot.get("title", ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, plot["file"]), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    for plot in report.get("plots", []):
        draw(report, plot, os.path.dirname(os.path.abspath(path)))


if __name__ == "__main__":
    main()
