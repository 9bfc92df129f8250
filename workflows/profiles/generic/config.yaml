# A Snakemake profile for any batch scheduler with a submit command (docs/studies.md): every
# run of a study becomes one job script, handed to ./submit with the run's threads, memory
# (MiB) and wall time (minutes), all computed from the run's size
# (workflows/lib/study_sizes.py). ./submit turns them into the options of qsub (PBS/Torque,
# the default; VOUSSOIR_SCHEDULER=sge for Grid Engine) or bsub (VOUSSOIR_SCHEDULER=lsf); edit
# it for another scheduler. Job completion is seen through the flag files Snakemake's job
# scripts write, so the study's directory must be on a file system the nodes share. The
# aggregate and the built-in surfaces run where scripts/study runs.
#
#   scripts/study workflows/fig12.yaml --profile generic [--jobs 50]
cluster: "submit {threads} {resources.mem_mb} {resources.runtime}"
jobs: 50
latency-wait: 60
keep-going: true
rerun-incomplete: true
printshellcmds: true
