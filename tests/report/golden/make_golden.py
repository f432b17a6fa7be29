#!/usr/bin/env python3
"""Writes sample_logs_validate.json from a `preylab validate --seed 1` results.json on
sample_logs/ (the fields golden_test.cpp compares). Regenerate only when sample_logs/ or the
documented method changes, check the differences by hand, and say why in the commit.
Usage: make_golden.py RESULTS_JSON > tests/report/golden/sample_logs_validate.json"""
import json
import sys

FIELDS = {
    "friedman": ["source", "metric", "scope", "statistic", "p_value", "n_blocks"],
    "capture_percent": ["source", "setup", "strategy", "percent", "captured", "appeared", "best"],
    "pairwise": ["source", "metric", "scope", "a", "b", "method", "p_value", "p_adjusted",
                 "floor_p"],
    "validation": ["setup", "metric", "a", "b", "sim_decision", "real_decision", "floor_p",
                   "n_for_alpha", "n_needed", "agreement"],
    "verdicts": ["scope", "verdict", "verdict_text"],
    "family": ["scope", "metric", "kind", "rejected"],
    # The design's look (recorded_at is left out: the store sets it when the look is recorded).
    "looks": ["look", "design", "lab_runs", "lab_runs_per_cell", "is_new", "verdicts"],
    "members": ["scope", "metric", "kind", "strategy", "a", "b", "cells", "margin", "margin_rule",
                "estimate", "claim", "inside", "differs", "beyond", "opposite_sign"],
}

results = json.load(open(sys.argv[1]))
golden = {"_comment": "Pinned output of `preylab validate --seed 1` on sample_logs/ (default "
                      "resamples 1e5), the study's first validation (look 1), made by "
                      "make_golden.py; regenerate only when sample_logs/ or the documented method "
                      "changes, and say why in the commit."}
for table, keys in FIELDS.items():
    golden[table] = [{k: row[k] for k in keys if k in row} for row in results.get(table, [])]
json.dump(golden, sys.stdout, indent=1, ensure_ascii=False)
print()
