"""Design sizes shared by the benchmark sections."""

#: points of a blue-noise Delaunay complex (seed 1) giving about this many rosettes, layers 2
#: (1300 → 1001, 10900 → 10005, 480 → 301, 210 → 98)
ROSETTE_POINTS = {1000: 1300, 10000: 10900, 300: 480, 100: 210}
