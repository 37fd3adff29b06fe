# Default workflow profile: plain `snakemake` in the repository root runs the full reproduction
# with these settings. Snakemake looks for profiles/default/ beside the Snakefile; the top-level
# link profiles -> workflow/profiles points it here. A command-line option overrides its entry
# (`snakemake --cores 2`); `--workflow-profile none` ignores the file.
cores: all                 # every core of the machine (each rule's script is single-threaded)
# the documented rerun triggers (README, "What reruns after a change"): file times, params (the
# settings and library-source hashes), input files, software environment and the rule's script
rerun-triggers: [mtime, params, input, software-env, code]
rerun-incomplete: true     # an output left by an interrupted job is rebuilt, not trusted
show-failed-logs: true     # a failed job prints its rule log (the traceback) to the console
