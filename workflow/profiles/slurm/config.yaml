# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, pinned in environment.txt).
# Use from the repository root:  snakemake --profile workflow/profiles/slurm
# Account and partition are site settings: add them on the command line, e.g.
#   --default-resources slurm_account=<account> slurm_partition=<partition>
# Resources are the benchmark figures (results/benchmarks/*.tsv, one full run on a 2-core
# workstation) with margin: runtime about 5x the longest wall time (at least 10 min), mem_mb
# about 2x the largest max_rss. Every script is single-threaded (cpu_time <= wall time).
executor: slurm
jobs: 25
latency-wait: 60
retries: 1
rerun-incomplete: true
default-resources:
  runtime: 10        # min; plots 2-4 s, analysis and report seconds
  mem_mb: 1000       # MB; plots max_rss about 200 MB
  cpus_per_task: 1
set-threads:
  compile_kernels: 1
  simulate_coupled: 1
  simulate_case_models: 1
  simulate_realisations: 1
  simulate_sweep: 1
  simulate_variants: 1
  simulate_sensitivity: 1
  compute_wheelset_modes: 1
  compute_track_modes: 1
  compute_track_receptance: 1
set-resources:
  compile_kernels:           # 48-70 s (the kernels compiled once for every run after it), max_rss 530 MB
    runtime: 10
    mem_mb: 1000
  simulate_coupled:          # one run: 9-75 s wall, max_rss 401-606 MB (0.5 s sweep, 1 s harmonic, 2 s white-noise runs)
    runtime: 10
    mem_mb: 1300
  simulate_case_models:      # five runs: 15-18 s, max_rss 335-346 MB
    runtime: 10
    mem_mb: 1300
  simulate_realisations:     # eight runs: 15-20 s, max_rss 337-586 MB
    runtime: 10
    mem_mb: 1300
  simulate_sweep:            # eleven runs: 20-21 s, max_rss 338-340 MB
    runtime: 10
    mem_mb: 1300
  simulate_variants:         # six runs: 19-25 s, max_rss 345-389 MB
    runtime: 10
    mem_mb: 1300
  simulate_sensitivity:      # four runs: 12-14 s, max_rss 570 MB
    runtime: 10
    mem_mb: 1300
  compute_wheelset_modes:    # 7.5-9.3 s, max_rss 266-394 MB
    runtime: 10
    mem_mb: 1000
  compute_track_modes:       # 22-26 s, max_rss 228-236 MB
    runtime: 10
    mem_mb: 1000
  compute_track_receptance:  # 39-99 s, max_rss 141-237 MB
    runtime: 15
    mem_mb: 500
  compute_contact_geometry:  # 3.5-4.3 s, max_rss 146-148 MB
    runtime: 10
    mem_mb: 500
