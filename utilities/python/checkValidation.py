#!/usr/bin/env python3
"""Pass/fail judgement of a case's postProcessing/validation.csv, called by the ctest validation tests.

Each -check is 'NAME OP LIMIT' with OP one of <=, >=, <, >:
  NAME.rel_error  compares abs(rel_error) of row NAME (so a tolerance reads 'bottom_pressure.rel_error<=0.02');
  NAME.value / NAME.reference, or a bare NAME, compare that row's value (reference) as written.
Every check is printed with PASS/FAIL and the measured number; the exit code is 1 if any check fails or names a
quantity (or an empty cell) that the file does not have, so a missing result never passes.

Usage: checkValidation.py -case DIR -check 'max_abs_rel_error<=0.05' [-check ...]
"""
import argparse
import operator
import re

import mmpsPost as mp

OPS = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt}
CHECK = re.compile(r"^\s*(.+?)\s*(<=|>=|<|>)\s*([^<>=]+?)\s*$")
COLUMNS = {"value": 0, "reference": 1, "rel_error": 2}


def measure(table, name):
    """(measured number or None, label) for a check's NAME; rel_error is taken in absolute value."""
    quantity, column = name, "value"
    if name not in table and "." in name and name.rsplit(".", 1)[1] in COLUMNS:
        quantity, column = name.rsplit(".", 1)
    if quantity not in table:
        return None, f"quantity '{quantity}' not in validation.csv"
    x = table[quantity][COLUMNS[column]]
    if x is None:
        return None, f"'{quantity}' has no {column}"
    return (abs(x) if column == "rel_error" else x), None


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".", help="case directory (default: .)")
    p.add_argument("-check", action="append", required=True, metavar="'NAME<=LIMIT'", help="a check (repeatable)")
    a = p.parse_args()

    checks = []
    for c in a.check:
        m = CHECK.match(c)
        try:
            checks.append((c.strip(), m.group(1), m.group(2), float(m.group(3))))
        except (AttributeError, ValueError):
            raise mp.PostError(f"-check '{c}': 'NAME<=LIMIT' expected (operators <=, >=, <, >; LIMIT a number)")
    table = mp.read_validation(a.case)

    failed = 0
    for text, name, op, limit in checks:
        x, why = measure(table, name)
        ok = x is not None and OPS[op](x, limit)  # NaN compares false: fails
        failed += not ok
        shown = f"{x:.6g}" if x is not None else why
        print(f"{'PASS' if ok else 'FAIL'}  {text:40s} measured {shown}")
    if "wall_time_s" in table and table["wall_time_s"][0] is not None:
        print(f"      wall time {table['wall_time_s'][0]:.6g} s")
    print(f"{len(checks) - failed}/{len(checks)} checks passed")
    return 1 if failed else 0


if __name__ == "__main__":
    mp.run_cli(main)
