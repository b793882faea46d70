"""The geometry engine: complex → packing → selection → patch → motifs → strands, in numpy and
scipy only (it never imports GL, glfw or imgui; tests/test_architecture.py checks it).

Stages are pure functions between frozen records; ``model.Model`` is the one object that
holds state. Importing this package imports nothing: import the stage modules themselves.
"""
