# Profile of the reduced reproduction: from the repository root, `snakemake --profile .test` runs
# the pipeline in the working directory .test/ (outputs in .test/results/, the full run's results/
# untouched) with the config .test/config/config.yaml in place of workflow/config/config.yaml.
# The default workflow profile (workflow/profiles/default: cores, rerun triggers) still applies.
directory: .test
configfile: config/config.yaml     # beside this file
replace-workflow-config: true      # the reduced config alone, not merged into the full one
