# Fig. 12 of the paper as a study: one dome under every pattern we have, as scripts/fig12 runs
# it. The dome is `voussoir surface dome` (radius 10, 60° cap: the built-in default's); the
# patterns are the 11 Archimedean tilings (`voussoir tiling --list`) and every tiling file of the
# authors' TilePattern/ (15), all scaled to a mean side length of 1.2 on the surface (`edges`),
# thickness 0.5, the outer loop choosing K_E and K_D, the default merge (joins by shape;
# K_S_paper_rule is the paper's rule) and the equilibrium of each shell. 26 runs, 2 minutes on 2
# cores (2026-12-25).
#
#   scripts/study workflows/fig12.yaml
name: fig12
description: "Fig. 12: the dome under every Archimedean tiling and every TilePattern/ file."
surfaces:
  - builtin: dome
tilings:
  - archimedean: all
  - files: "{data}/TilePattern/*.obj"
product:
  edges: [1.2]
  thicknesses: [0.5]
  clusters: [outer]
