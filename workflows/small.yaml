# The smallest study: the built-in dome (`voussoir surface dome`: radius 10, 60° cap) tiled with
# squares at two edge lengths, thickness 0.5, the outer loop choosing K_E and K_D. Two runs of a
# few seconds each; the end-to-end test (tests/workflows/study_test.py) and
# scripts/check-determinism run it.
#
#   scripts/study workflows/small.yaml
name: small
description: The built-in dome tiled with squares at two edge lengths.
surfaces:
  - builtin: dome
tilings:
  - archimedean: 4^4
product:
  scales: [2, 2.5]
  thicknesses: [0.5]
  clusters: [outer]
