#!/usr/bin/env python3
"""The last row of APPL pomdpsol's progress table in its output FILE, as "time lower upper"
("nan nan nan" when it printed none). Used by run_bench.sh and vs_sarsop.sh."""
import re
import sys

ROW = re.compile(r"^\s*[0-9.]+\s+[0-9]+\s+[0-9]+\s+[-0-9.e+]+\s+[-0-9.e+]+")  # time #trial #backup lbound ubound
rows = [line.split() for line in open(sys.argv[1]) if ROW.match(line)]
print(" ".join(rows[-1][i] for i in (0, 3, 4)) if rows else "nan nan nan")
