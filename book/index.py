# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # ladar-book
#
# This book reproduces, chapter by chapter, the Master's thesis of Christel (Air Force Institute
# of Technology, 2011), *Two Dimensional Positioning and Heading Solution for Flying Vehicles
# using a Line-Scanning Laser Radar*, and goes on where it stopped.
#
# ## What the thesis did
#
# A quadrotor flying indoors carries a SICK LD-OEM 1000, a laser that sweeps a full circle ten
# times a second. The thesis estimates the vehicle's position and heading from nothing but
# consecutive scans, by *histogram correlation*: the directions of the scan's segments, binned at
# 0.1° and circularly correlated between two scans, give the turn; once both scans are rotated
# onto their main wall direction, histograms of the points' distances along the two axes (1 cm
# bins, modulo a 4 m window) give the move. It simulates the scans in 2D and 3D rooms from a
# non-linear quadrotor's four flight profiles, studies noise, a moving-average smoothing filter,
# update rates, 2D against 3D, a four-minute run and a hallway with Monte Carlo trials (25 per
# setting), compares a line extractor, and tests the method on its own laser in its lab against a
# total station.
#
# ## How to read this book
#
# Every chapter is a Python script (`book/NN_topic.py`, jupytext "percent" format) that imports
# the `ladar_core` package, regenerates the thesis's figures and numbers, and puts them beside the
# thesis's values. `make book` executes all chapters headless and builds this HTML book; `make
# lab` opens them in JupyterLab, where any parameter of a chapter's first cell (`SEED`, `QUICK`,
# the number of trials) can be changed and the chapter run again.
#
# Each chapter states what stands in for what the thesis had and we do not: the LD-OEM 1000 is a
# simulated scanner with the data sheet's errors, the AFIT ANT Center is a reconstructed layout of
# the same shape, and the lab runs against a total station are the public Intel and ACES laser
# logs, scored with the reference relations of Kümmerle et al. (2009). Each chapter also runs
# the package's improved histogram matcher — the thesis's method with a motion prior, sub-bin
# peaks, degeneracy flags, keyframes (revisited when the scanner comes back), de-skewing and a
# point-to-line refinement — beside the thesis's method as written, and, where it helps, Open3D's
# ICP and a line-based matcher.
#
# The table below is generated when the book is built: every chapter records what it reproduced,
# with the thesis's value, ours and a status, and this page collects them.

# %% tags=["parameters"]
QUICK = False
RESULTS_DIR = "../build/full/results"
TARGETS = "../data/thesis_targets.md"

# %% tags=["remove-input"]
import pandas as pd
from IPython.display import Markdown, display

from ladar_core.evaluation.results import STATUSES, collect_reproduction, target_refs, write_results

rows = collect_reproduction(RESULTS_DIR)
targets = target_refs(TARGETS)
answered = {row["ref"] for row in rows}
unanswered = [ref for ref in targets if ref not in answered]
unknown = sorted(answered - set(targets))
summary = pd.DataFrame(rows, columns=["chapter", "ref", "what", "thesis", "ours", "status", "note"])
counts = summary["status"].value_counts().reindex(list(STATUSES), fill_value=0)

scale = "quick mode (reduced trials)" if QUICK else "full scale (the thesis's 25 trials)"
display(
    Markdown(
        f"## The reproduction summary\n\n"
        f"Built at {scale}: {len(summary)} comparisons over {len(answered)} of the thesis's "
        f"{len(targets)} targets — " + ", ".join(f"{counts[s]} {s}" for s in STATUSES) + "."
    )
)


# %% tags=["remove-input"]
# The chapter as its number (the table has to fit the page's column; its CSS class, from
# book/_static/book.css, lets the text wrap in its cells).
order = {ref: i for i, ref in enumerate(targets)}
table = (
    summary.assign(_order=summary["ref"].map(order).fillna(len(order)))
    .sort_values(["_order", "chapter"], kind="stable")
    .drop(columns="_order")
    .assign(chapter=lambda rows: rows["chapter"].str.split("_").str[0])
    .rename(columns={"chapter": "ch.", "note": "why it differs / what stands in"})
)
(
    table.style.hide(axis="index")
    .set_table_attributes('class="reproduction"')
    .map(lambda status: "font-weight: bold", subset=["status"])
    .set_properties(**{"text-align": "left", "vertical-align": "top"})
)

# %% tags=["remove-input"]
if unanswered:
    display(Markdown("**Targets no chapter has answered yet:** " + ", ".join(unanswered) + "."))
if unknown:
    display(Markdown("**Rows whose ref is not among the targets:** " + ", ".join(unknown) + "."))
_ = write_results(
    RESULTS_DIR,
    "index",
    {
        "quick": QUICK,
        "targets": len(targets),
        "answered": sorted(answered),
        "unanswered": unanswered,
        "unknown_refs": unknown,
        "rows": len(summary),
        "status_counts": counts.to_dict(),
    },
)

# %% [markdown]
# ## Chapters
#
# ```{tableofcontents}
# ```
