#!/usr/bin/env python3
"""Seeds of fuzz_files that carry a constraint file: every catalogue case
with a case file becomes MESH + "\\n#CASE\\n" + CASE in corpus/fuzz_files/
(the plain meshes are seeds as they are: run.sh adds tests/bad_input/meshes).
The seeds of fuzz_unwrap are a merged corpus of earlier runs (see README.md).
Usage: python3 tests/fuzz/make_seeds.py"""

import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
CATALOGUE = os.path.join(os.path.dirname(HERE), "bad_input")

out = os.path.join(HERE, "corpus", "fuzz_files")
os.makedirs(out, exist_ok=True)
with open(os.path.join(CATALOGUE, "catalogue.json")) as f:
    cases = json.load(f)["cases"]
for case in cases:
    if "case" not in case:
        continue
    with open(os.path.join(CATALOGUE, case["mesh"])) as f:
        mesh = f.read()
    with open(os.path.join(CATALOGUE, case["case"])) as f:
        text = f.read()
    with open(os.path.join(out, case["id"] + ".seed"), "w") as f:
        f.write(mesh.rstrip("\n") + "\n#CASE\n" + text)
