"""Evaluate an FLL engine with pyfuzzylite on CSV rows of inputs; print one CSV row of outputs each.

usage: python3 pyfuzzylite_eval.py ENGINE.fll INPUTS.csv

pyfuzzylite 8 evaluates whole columns at once (numpy arrays), so all rows go in one pass.
"""
import sys

import fuzzylite as fl
import numpy as np

engine = fl.FllImporter().from_file(sys.argv[1])
rows = np.loadtxt(sys.argv[2], delimiter=",", ndmin=2)
for column, variable in enumerate(engine.input_variables):
    variable.value = rows[:, column]
engine.process()
outputs = np.column_stack([np.broadcast_to(v.value, (len(rows),)) for v in engine.output_variables])
for row in outputs:
    print(",".join(repr(float(x)) for x in row))
