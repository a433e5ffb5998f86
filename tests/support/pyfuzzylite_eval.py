"""Evaluate an FLL engine with pyfuzzylite on CSV rows of inputs; print one CSV row of outputs each.

usage: python3 pyfuzzylite_eval.py ENGINE.fll INPUTS.csv
"""
import sys

import fuzzylite as fl

engine = fl.FllImporter().from_file(sys.argv[1])
inputs = [v.name for v in engine.input_variables]
outputs = [v.name for v in engine.output_variables]
with open(sys.argv[2]) as rows:
    for row in rows:
        values = [float(x) for x in row.split(",")]
        for name, value in zip(inputs, values):
            engine.input_variable(name).value = value
        engine.process()
        print(",".join(repr(float(engine.output_variable(name).value)) for name in outputs))
