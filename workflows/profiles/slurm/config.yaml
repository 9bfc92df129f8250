# A Snakemake profile for Slurm (docs/studies.md): every run of a study is one sbatch job,
# through Snakemake 7's built-in Slurm executor, with the run's threads as --cpus-per-task,
# its mem_mb as --mem and its runtime (minutes) as -t, all computed from the run's size
# (workflows/lib/study_sizes.py). The aggregate and the built-in surfaces run where
# scripts/study runs (the login node): they take seconds.
#
#   scripts/study workflows/fig12.yaml --profile slurm [--jobs 100]
#
# Snakemake guesses the account (sacct) and the partition (sinfo's default) when none is
# given; to set them, uncomment and edit (or pass `-- --default-resources slurm_account=X
# slurm_partition=Y`):
# default-resources:
#   - slurm_account=myaccount
#   - slurm_partition=standard
slurm: true
jobs: 100
latency-wait: 60
max-status-checks-per-second: 0.5
keep-going: true
rerun-incomplete: true
printshellcmds: true
