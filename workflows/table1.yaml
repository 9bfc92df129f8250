# Table 1 of the paper as a study: the runs of the Table 1 harness (benchmarks/table1/,
# `scripts/bench table1`), one `voussoir run` per row and variant, with the harness's inputs and
# options, so that this study's aggregate agrees with the harness's table1.csv row for row
# (tests/workflows/table1_agreement.py checks it on the --quick rows):
#
#   ours         the row's Model_remeshed input as the base mesh (the harness's run_pipeline
#                with base_mesh), its tau, K_E and K_D fixed, the mesh optimized within the
#                row's bounds: 0.5 h, raised to the authors' own mesh's largest distance where
#                theirs is farther, and planarity 0.02 h, raised where theirs is less planar
#                (the harness measures them; the values here are its, of 2026-12-25);
#   theirs-mesh  the authors' optimized base mesh (upstream-run/<case>/, else result/...), built
#                and merged without optimizing it (--no-optimize); optional: left out when
#                neither file is here, as the harness skips it.
#
# The merge is the harness's: exhaustive (m = n = 0), across polygon clusters, 80 000 trials,
# then joins by shape; each run gives both of the harness's lines: `ours` is the paper's rule
# (K_S_paper_rule and the paper_rule_* errors: the merge before its first join) and
# `ours+joins` the final K_S and errors. No equilibrium (--no-analyze), as the harness.
# The harness's third variant, `result` (the authors' result shell evaluated), is no
# `voussoir run` (it is `voussoir evaluate` on their files) and is not here; rows without an
# input in the authors' data are not here either (the harness skips them). Runs ordered by row.
#
#   scripts/study workflows/table1.yaml             (6 min on 2 cores, 2026-12-25)
#   scripts/study workflows/table1.yaml --runs 'r2*'  (the --quick rows 21 to 24)
name: table1
description: "Table 1 of Chen et al. 2023: the harness's rows (ours, theirs-mesh) as runs."
surfaces:
  - base_mesh: "{data}/Model_remeshed/Flower_3^6-6^2_F181.obj"
  - name: Flower_3^6-6^2_F181_theirs
    base_mesh: ["{upstream_run}/Flower_3^6-6^2_F181/base_mesh_optimized.obj", "{data}/result/fig_1_teaser/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/CurveMesh_3^3-4^2_F399.obj"
  - base_mesh: "{data}/Model_remeshed/MonkeySaddle_4^4_F323.obj"
  - name: MonkeySaddle_4^4_F323_theirs
    base_mesh: ["{upstream_run}/MonkeySaddle_4^4_F323/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Roof_3^6_F198.obj"
  - name: Roof_3^6_F198_theirs
    base_mesh: ["{upstream_run}/Roof_3^6_F198/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Blob_3^6-6^2_F400.obj"
  - base_mesh: "{data}/Model_remeshed/Arch_6^3_F259.obj"
  - name: Arch_6^3_F259_theirs
    base_mesh: ["{upstream_run}/Arch_6^3_F259/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Snow_3^6_F204.obj"
  - base_mesh: "{data}/Model_remeshed/Vouga_3^6_F444.obj"
  - name: Vouga_3^6_F444_theirs
    base_mesh: ["{upstream_run}/Vouga_3^6_F444/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Pentagon_3^2-4-3-4_F456.obj"
  - base_mesh: "{data}/Model_remeshed/Cylinder_4^4_F475.obj"
  - name: Cylinder_4^4_F475_theirs
    base_mesh: ["{upstream_run}/Cylinder_4^4_F475/base_mesh_optimized.obj", "{data}/result/fig_14_curvature/Cylinder/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Hyperbolic_4^4_F423.obj"
  - name: Hyperbolic_4^4_F423_theirs
    base_mesh: ["{upstream_run}/Hyperbolic_4^4_F423/base_mesh_optimized.obj", "{data}/result/fig_14_curvature/Hyperbolic/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Igloo_4^4_F458.obj"
  - name: Igloo_4^4_F458_theirs
    base_mesh: ["{upstream_run}/Igloo_4^4_F458/base_mesh_optimized.obj", "{data}/result/fig_14_curvature/Igloo/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Blob_6^3_250.obj"
  - base_mesh: "{data}/Model_remeshed/Dome_F45.obj"
  - name: Dome_F45_theirs
    base_mesh: ["{upstream_run}/Dome_F45/base_mesh_optimized.obj", "{data}/result/fig_17_fabrication/Dome/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Arch_4-8^2_F81.obj"
  - name: Arch_4-8^2_F81_theirs
    base_mesh: ["{upstream_run}/Arch_4-8^2_F81/base_mesh_optimized.obj", "{data}/result/fig_17_fabrication/Arch/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Hyperbolic_3^2-4-3-4_F103.obj"
  - name: Hyperbolic_3^2-4-3-4_F103_theirs
    base_mesh: ["{upstream_run}/Hyperbolic_3^2-4-3-4_F103/base_mesh_optimized.obj", "{data}/result/fig_17_fabrication/Hyperbolic/base_mesh_optimized.obj"]
  - base_mesh: "{data}/Model_remeshed/Roof_6^3_F133.obj"
  - name: Roof_6^3_F133_theirs
    base_mesh: ["{upstream_run}/Roof_6^3_F133/base_mesh_optimized.obj", "{data}/result/fig_17_fabrication/Roof/base_mesh_optimized.obj"]
merges:
  table1: {exhaustive: true, merge_polygons: true, trial_budget: 80000}
args: [--no-analyze]
runs:
  - id: r01_Flower_3^6-6^2_F181_ours
    surface: Flower_3^6-6^2_F181
    thickness: 0.05
    clusters: [8, 16]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r01_Flower_3^6-6^2_F181_theirs-mesh
    surface: Flower_3^6-6^2_F181_theirs
    thickness: 0.05
    clusters: [8, 16]
    args: [--no-optimize]
    optional: true
  - id: r03_CurveMesh_3^3-4^2_F399_ours
    surface: CurveMesh_3^3-4^2_F399
    thickness: 0.03
    clusters: [1, 3]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r05_MonkeySaddle_4^4_F323_ours
    surface: MonkeySaddle_4^4_F323
    thickness: 0.03
    clusters: [1, 3]
    args: [--max-surface-distance, 1.0554968876083906, --max-planarity, 0.02]
  - id: r05_MonkeySaddle_4^4_F323_theirs-mesh
    surface: MonkeySaddle_4^4_F323_theirs
    thickness: 0.03
    clusters: [1, 3]
    args: [--no-optimize]
    optional: true
  - id: r06_Roof_3^6_F198_ours
    surface: Roof_3^6_F198
    thickness: 0.04
    clusters: [2, 6]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r06_Roof_3^6_F198_theirs-mesh
    surface: Roof_3^6_F198_theirs
    thickness: 0.04
    clusters: [2, 6]
    args: [--no-optimize]
    optional: true
  - id: r07_Blob_3^6-6^2_F400_ours
    surface: Blob_3^6-6^2_F400
    thickness: 0.03
    clusters: [2, 4]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r08_Arch_6^3_F259_ours
    surface: Arch_6^3_F259
    thickness: 0.04
    clusters: [2, 3]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r08_Arch_6^3_F259_theirs-mesh
    surface: Arch_6^3_F259_theirs
    thickness: 0.04
    clusters: [2, 3]
    args: [--no-optimize]
    optional: true
  - id: r09_Snow_3^6_F204_ours
    surface: Snow_3^6_F204
    thickness: 0.04
    clusters: [4, 8]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r10_Vouga_3^6_F444_ours
    surface: Vouga_3^6_F444
    thickness: 0.04
    clusters: [2, 12]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r10_Vouga_3^6_F444_theirs-mesh
    surface: Vouga_3^6_F444_theirs
    thickness: 0.04
    clusters: [2, 12]
    args: [--no-optimize]
    optional: true
  - id: r12_Pentagon_3^2-4-3-4_F456_ours
    surface: Pentagon_3^2-4-3-4_F456
    thickness: 0.03
    clusters: [2, 9]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r14_Cylinder_4^4_F475_ours
    surface: Cylinder_4^4_F475
    thickness: 0.02
    clusters: [1, 2]
    args: [--max-surface-distance, 0.7187236912527817, --max-planarity, 0.02]
  - id: r14_Cylinder_4^4_F475_theirs-mesh
    surface: Cylinder_4^4_F475_theirs
    thickness: 0.02
    clusters: [1, 2]
    args: [--no-optimize]
    optional: true
  - id: r15_Hyperbolic_4^4_F423_ours
    surface: Hyperbolic_4^4_F423
    thickness: 0.02
    clusters: [4, 6]
    args: [--max-surface-distance, 0.882735139115187, --max-planarity, 0.02]
  - id: r15_Hyperbolic_4^4_F423_theirs-mesh
    surface: Hyperbolic_4^4_F423_theirs
    thickness: 0.02
    clusters: [4, 6]
    args: [--no-optimize]
    optional: true
  - id: r16_Igloo_4^4_F458_ours
    surface: Igloo_4^4_F458
    thickness: 0.02
    clusters: [8, 20]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r16_Igloo_4^4_F458_theirs-mesh
    surface: Igloo_4^4_F458_theirs
    thickness: 0.02
    clusters: [8, 20]
    args: [--no-optimize]
    optional: true
  - id: r17_Blob_6^3_250_ours
    surface: Blob_6^3_250
    thickness: 0.02
    clusters: [1, 6]
    args: [--max-surface-distance, 1.81, --max-planarity, 0.02]
  - id: r21_Dome_F45_ours
    surface: Dome_F45
    thickness: 0.18
    clusters: [4, 6]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r21_Dome_F45_theirs-mesh
    surface: Dome_F45_theirs
    thickness: 0.18
    clusters: [4, 6]
    args: [--no-optimize]
    optional: true
  - id: r22_Arch_4-8^2_F81_ours
    surface: Arch_4-8^2_F81
    thickness: 0.08
    clusters: [2, 6]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r22_Arch_4-8^2_F81_theirs-mesh
    surface: Arch_4-8^2_F81_theirs
    thickness: 0.08
    clusters: [2, 6]
    args: [--no-optimize]
    optional: true
  - id: r23_Hyperbolic_3^2-4-3-4_F103_ours
    surface: Hyperbolic_3^2-4-3-4_F103
    thickness: 0.08
    clusters: [3, 7]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.02]
  - id: r23_Hyperbolic_3^2-4-3-4_F103_theirs-mesh
    surface: Hyperbolic_3^2-4-3-4_F103_theirs
    thickness: 0.08
    clusters: [3, 7]
    args: [--no-optimize]
    optional: true
  - id: r24_Roof_6^3_F133_ours
    surface: Roof_6^3_F133
    thickness: 0.05
    clusters: [4, 10]
    args: [--max-surface-distance, 0.5, --max-planarity, 0.03545731957675307]
  - id: r24_Roof_6^3_F133_theirs-mesh
    surface: Roof_6^3_F133_theirs
    thickness: 0.05
    clusters: [4, 10]
    args: [--no-optimize]
    optional: true
