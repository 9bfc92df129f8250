# Fig. 16 of the paper as a study: reuse against the number of elements, on the paper's own
# Fig. 16 data, Table 1's four Blob rows (as `scripts/fig16 --table1-blob` runs them): the
# authors' Model/Blob.obj tiled with hexagons (6^3) at a scale aimed at each row's N (0.059
# gives N 259, and N goes as 1 / scale^2: scale = 0.059 sqrt(259 / N), to 4 decimals), each
# row's thickness, K_E 1 and K_D 6 fixed, no equilibrium (its assembly sequence takes minutes on
# the larger shells), the default merge (joins by shape; K_S_paper_rule is the paper's rule).
# Long: 16 minutes on 2 cores (2026-12-25), most of it merging the two larger shells.
#
#   scripts/study workflows/fig16.yaml
name: fig16
description: "Fig. 16: Table 1's four Blob sizes (N 251, 750, 2 286, 5 631 in the paper)."
surfaces:
  - file: "{data}/Model/Blob.obj"
tilings:
  - archimedean: 6^3
args: [--no-analyze]
runs:
  - {id: Blob_N251, surface: Blob, tiling: 6^3, scale: 0.0599, thickness: 0.02, clusters: [1, 6]}
  - {id: Blob_N750, surface: Blob, tiling: 6^3, scale: 0.0347, thickness: 0.01, clusters: [1, 6]}
  - {id: Blob_N2286, surface: Blob, tiling: 6^3, scale: 0.0199, thickness: 0.008, clusters: [1, 6]}
  - {id: Blob_N5631, surface: Blob, tiling: 6^3, scale: 0.0127, thickness: 0.003, clusters: [1, 6]}
