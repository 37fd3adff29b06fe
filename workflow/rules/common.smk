# Helper functions of the rules; no rules here. The scripts import the project's installed
# packages (pip install -e .), never through PYTHONPATH.
import functools
import re
import types
from pathlib import Path

from pipeline.source import library_sha256


WORKFLOW_ROOT = Path(workflow.current_basedir.get_path_or_uri(secret_free=True)).parents[1]
"""The repository root: the folder of ``workflow/``, where the project's packages sit."""


def library_source(script):
    """SHA-256 of the project modules a rule's script imports (``params: library``): an edit of any
    of them reruns the rule, an edit elsewhere does not (Snakemake's code trigger sees the script)."""
    return library_sha256(WORKFLOW_ROOT / "workflow" / "scripts" / script, root=WORKFLOW_ROOT)


def parameter_file(name):
    """Path of the parameter set ``name`` (wheelset, vehicle, track, contact) chosen in config; a
    set the pipeline writes (``results/config/``, the calibrated wheelset) read from the archive
    with use_archive."""
    path = config["parameters"][name]
    return stage_input(path) if path.startswith("results/") else path


def sweep_cases():
    """Case names ``sweep_v{speed}`` of the speed sweep (config ``sweep.speeds_kmh``)."""
    return [f"sweep_v{speed}" for speed in config["sweep"]["speeds_kmh"]] if "sweep" in config else []


VARIANT_SEPARATOR = "-"
"""Joins a case and a model variant into a run's case name, ``{case}-{variant}`` (config
``analysis.variants``); case and variant names must not contain it."""


@functools.cache
def variant_cases():
    """``{run case name: (base case, variant)}`` of config ``analysis.variants``, names checked."""
    if "variants" not in config["analysis"]:
        return {}
    block = config["analysis"]["variants"]
    base = analysis_cases([block["case"]], "analysis.variants.case")[0]
    names = [base, *block["variants"]]
    bad = [n for n in names if VARIANT_SEPARATOR in n]
    if bad:
        raise ValueError(f"config analysis.variants: names {bad} must not contain '{VARIANT_SEPARATOR}'")
    return {f"{base}{VARIANT_SEPARATOR}{v}": (base, v) for v in block["variants"]}


REALISATION_SEPARATOR = "-seed"
"""Joins a white-noise case and a seed of its ensemble into a run's case name, ``{case}-seed{seed}``."""


@functools.cache
def white_noise_ensemble():
    """``{case: [run case name per realisation]}`` of the white-noise ensembles (config
    ``analysis.white_noise.ensemble.seeds``, checked by :func:`analysis.ensemble.check_seeds`):
    realisation 0 is the case's own run, whose excitation seed must be the first seed; the
    realisation of seed ``s`` is the run ``{case}-seed{s}``, the case with that seed."""
    from analysis.ensemble import check_seeds

    block = config["analysis"]["white_noise"]
    seeds = check_seeds(block["ensemble"]["seeds"], "analysis.white_noise.ensemble.seeds")
    ensembles = {}
    for case in analysis_cases(block["cases"], "analysis.white_noise.cases"):
        own = config["cases"][case]["excitation"].get("seed")
        if own != seeds[0]:
            raise ValueError(
                f"config analysis.white_noise.ensemble.seeds: the first seed, {seeds[0]}, must be the seed of "
                f"case '{case}' (cases.{case}.excitation.seed = {own}), whose own run is the first realisation"
            )
        ensembles[case] = [case, *(f"{case}{REALISATION_SEPARATOR}{seed}" for seed in seeds[1:])]
    return ensembles


@functools.cache
def realisation_cases():
    """``{run case name: (case, seed)}`` of the white-noise realisations beyond each case's own run."""
    seeds = config["analysis"]["white_noise"]["ensemble"]["seeds"]
    out = {}
    for case, runs in white_noise_ensemble().items():
        out.update({run: (case, seed) for run, seed in zip(runs[1:], seeds[1:])})
    clash = sorted(set(out) & set(variant_cases()))
    if clash:
        raise ValueError(f"config analysis.variants: run names {clash} are also white-noise realisations; rename the variants")
    return out


def case_config(wildcards):
    """Config block of one simulation case: a case of config ``cases``, a sweep case
    ``sweep_v{speed}``, a model variant ``{case}-{variant}`` (the case with the variant's
    settings, config ``analysis.variants``) or a white-noise realisation ``{case}-seed{seed}``
    (the case with that excitation seed, config ``analysis.white_noise.ensemble``)."""
    if wildcards.case in config["cases"]:
        return config["cases"][wildcards.case]
    if wildcards.case in variant_cases():
        base, variant = variant_cases()[wildcards.case]
        return {**config["cases"][base], **config["analysis"]["variants"]["variants"][variant]}
    if wildcards.case in realisation_cases():
        base, seed = realisation_cases()[wildcards.case]
        case = config["cases"][base]
        return {**case, "excitation": {**case["excitation"], "seed": seed}}
    if wildcards.case in sweep_cases():
        sweep = config["sweep"]
        i = sweep_cases().index(wildcards.case)
        if len(sweep["time_steps"]) != len(sweep["speeds_kmh"]):
            raise ValueError("config sweep.time_steps: expected one time step per entry of sweep.speeds_kmh")
        case = {"speed_kmh": float(sweep["speeds_kmh"][i]), "time_step": sweep["time_steps"][i],
                "duration": sweep["duration"], "excitation": sweep["excitation"]}
        if "wheelset_mass" in sweep:
            case["wheelset_mass"] = sweep["wheelset_mass"]
        return case
    raise ValueError(
        f"unknown simulation case '{wildcards.case}': expected one of {sorted(config['cases'])} "
        f"(workflow/config/config.yaml, cases), a sweep case {sweep_cases()} (sweep.speeds_kmh) or a "
        f"model variant {sorted(variant_cases())} (analysis.variants) or a white-noise realisation "
        f"{{case}}{REALISATION_SEPARATOR}{{seed}} (analysis.white_noise.ensemble)"
    )


def simulation_inputs(wildcards):
    """Parameter files and profiles of a run, plus the wheelset modes and the irregularity file
    (excitation type ``file``) where the run needs them.

    The wheelset modes go to every elastic run (EW, EW-qs and the stiff pair), to a ``first_bending`` wavelength, and to every
    run, rigid ones too, whose case does not say ``wheelset_mass: vehicle``: such a run takes the
    wheelset's rigid-body mass and inertias from the FE dataset (dynamics.simulate.
    wheelset_rigid_body), so the rigid and the elastic run of a case use the same values."""
    inputs = {
        "vehicle": parameter_file("vehicle"),
        "track": parameter_file("track"),
        "contact": parameter_file("contact"),
        "wheelset": parameter_file("wheelset"),
        "wheel": config["profiles"]["wheel"],
        "rail": config["profiles"]["rail"],
    }
    case = case_config(wildcards)
    excitation = case["excitation"]
    fe_mass = case.get("wheelset_mass", "fe") != "vehicle"
    if wildcards.model != "rigid" or excitation.get("wavelength") == "first_bending" or fe_mass:
        inputs["wheelset_modes"] = "results/fem/wheelset_modes.nc"
    if excitation.get("type") == "file":
        inputs["irregularity"] = excitation["path"]
    return inputs


def sensitivity_cases():
    """Cases of config ``sensitivity``, each a harmonic case whose RW run does not depend on the FE
    wheelset (a numeric wavelength and ``wheelset_mass: vehicle``), so that the other wheelset's EW
    runs are compared with the study's RW runs; report cases checked to be among them. None
    without a ``sensitivity`` block, or with use_archive when the archive holds no sensitivity
    (an archive built before it; a warning says so)."""
    if "sensitivity" not in config:
        return []
    if not archive_holds(["results/fem/wheelset_sensitivity/wheelset_modes.nc"]):
        from snakemake.logging import logger

        logger.warning(
            "use_archive=true: the archive holds no wheelset sensitivity (config sensitivity); the report "
            "leaves its section out: rebuild the archive (rule build_archive) from a full run to include it"
        )
        return []
    sensitivity = config["sensitivity"]
    names = analysis_cases(sensitivity["cases"], "sensitivity.cases")
    for name in names:
        case = config["cases"][name]
        excitation = case["excitation"]
        if excitation["type"] != "harmonic" or not isinstance(excitation.get("wavelength"), (int, float)):
            raise ValueError(
                f"config sensitivity.cases: case '{name}' must have a harmonic excitation with a wavelength "
                f"in m (got {excitation}); its RW run would otherwise depend on the wheelset set"
            )
        if case.get("wheelset_mass", "fe") != "vehicle":
            raise ValueError(
                f"config sensitivity.cases: case '{name}' must say 'wheelset_mass: vehicle' (its RW run "
                "would otherwise take the rigid-body mass of the study's FE wheelset)"
            )
    for key in ("reference_cases", "resonance_cases"):
        outside = [c for c in sensitivity[key] if c not in names]
        if outside:
            raise ValueError(f"config sensitivity.{key}: case(s) {outside} are not in sensitivity.cases {names}")
    return names


def sensitivity_simulation_inputs(wildcards):
    """Inputs of an EW run of the sensitivity: those of the case, with the sensitivity's wheelset
    set and its FE modes (``SENSITIVITY_CASES``, ``SENSITIVITY_FE`` of sensitivity.smk) in place of
    the study's."""
    if wildcards.case not in SENSITIVITY_CASES:
        raise ValueError(
            f"results/dynamics/wheelset_sensitivity/{wildcards.case}: not a case of config "
            f"sensitivity.cases {SENSITIVITY_CASES}"
        )
    inputs = simulation_inputs(wildcards)
    inputs["wheelset"] = config["sensitivity"]["wheelset"]
    inputs["wheelset_modes"] = SENSITIVITY_FE
    return inputs


def analysis_cases(names, setting):
    """Case names from the analysis config, each checked against the simulation cases."""
    missing = [name for name in names if name not in config["cases"]]
    if missing:
        raise ValueError(
            f"config {setting}: case(s) {missing} are not simulation cases; expected names from "
            f"config 'cases': {sorted(config['cases'])}"
        )
    return list(names)


def analysis_settings(section):
    """Settings of one analysis rule: its config block plus the channel and receptance position."""
    return {
        **config["analysis"][section],
        "channel": config["analysis"]["channel"],
        "receptance_position": config["analysis"]["receptance_position"],
    }


# Archive switch (config use_archive, rules in archive.smk): with use_archive=true the analysis,
# figure and report rules read the compact, checksummed copies in results/archive/ in place of
# the FE, track, contact and dynamics datasets, so that they rebuild without running those stages.
import hashlib

ARCHIVE = "results/archive"
ARCHIVE_MANIFEST = "results/archive/MANIFEST.sha256"
ARCHIVED_STAGES = (
    "results/config/",
    "results/fem/",
    "results/track/",
    "results/contact/",
    "results/dynamics/",
    "results/wear/",
    "results/stability/",
)


def use_archive():
    """Config ``use_archive`` as a bool (``--config use_archive=true`` arrives as the string 'true')."""
    return config.get("use_archive", False) in (True, "true")


@functools.cache
def archive_manifest():
    """``{path: sha256}`` of the archive, every file listed in MANIFEST.sha256 checked first."""
    manifest = Path(ARCHIVE_MANIFEST)
    if not manifest.is_file():
        raise ValueError(
            f"use_archive=true: {manifest} not found; build the archive from a full results tree "
            "with `snakemake --cores 1 build_archive`"
        )
    digests = {}
    for number, line in enumerate(manifest.read_text().splitlines(), start=1):
        digest, separator, name = line.partition("  ")
        if not separator or len(digest) != 64:
            raise ValueError(f"{manifest}, line {number}: expected '<sha256>  <path>' (sha256sum format)")
        path = Path(ARCHIVE, name)
        if not path.is_file():
            raise ValueError(f"archive file {path} (listed in {manifest}) is missing")
        actual = hashlib.sha256(path.read_bytes()).hexdigest()
        if actual != digest:
            raise ValueError(
                f"archive checksum mismatch: {path} has SHA-256 {actual}, {manifest} lists {digest}; "
                "restore the file from git or rebuild the archive (rule build_archive) from a full results tree"
            )
        digests[path.as_posix()] = digest
    return digests


ARCHIVE_LIBRARY = "results/archive/LIBRARY.sha256"


def warn_if_archive_source_differs():
    """Warn, naming each rule, where the archive's results come from other library source than
    the current one (``ARCHIVE_LIBRARY`` against :func:`library_source`)."""
    from snakemake.logging import logger

    record = Path(ARCHIVE_LIBRARY)
    if not record.is_file():
        logger.warning(f"use_archive=true: {record} not found: the archive does not record the library source it was built from")
        return
    for line in record.read_text().splitlines():
        digest, _, rule = line.partition("  ")
        current = library_source(f"{rule}.py")
        if digest != current:
            logger.warning(
                f"use_archive=true: the archived results of rule {rule} were computed by other library "
                f"source ({digest[:12]}) than the current one ({current[:12]}); rebuild the archive from a "
                "full run (rule build_archive) for results of this code"
            )


def archive_holds(paths):
    """True without use_archive, or when the archive has a copy of every one of ``paths``."""
    if not use_archive():
        return True
    return all(f"{ARCHIVE}/{path.removeprefix('results/')}" in archive_manifest() for path in paths)


def stage_input(paths):
    """Path(s) of FE/track/contact/dynamics datasets, or of their archived copies with use_archive."""
    if isinstance(paths, str):
        return _stage_path(paths)
    return [_stage_path(path) for path in paths]


def _stage_path(path):
    if not use_archive():
        return path
    if not path.startswith(ARCHIVED_STAGES):
        raise ValueError(f"{path}: not a dataset of the archived stages {ARCHIVED_STAGES}")
    archived = f"{ARCHIVE}/{path.removeprefix('results/')}"
    if archived not in archive_manifest():
        raise ValueError(
            f"use_archive=true: {path} has no archived copy ({archived} is not in {ARCHIVE_MANIFEST}); "
            "expected a case of the archive's analysis config: rebuild the archive (rule build_archive) "
            "from a full results tree that has this run"
        )
    return archived


def computed_targets(paths):
    """Targets that are FE/track/contact/dynamics datasets: none with use_archive (the archive stands in)."""
    return [] if use_archive() else list(paths)


def sweep_inputs(wildcards):
    """Wheelset modes and the rigid and elastic runs of the sweep and resonance cases."""
    cases = [*sweep_cases(), config["sweep"]["resonance_case"]]
    return {
        "wheelset_modes": stage_input("results/fem/wheelset_modes.nc"),
        "rigid": stage_input(expand("results/dynamics/{case}/rigid.nc", case=cases)),
        "elastic": stage_input(expand("results/dynamics/{case}/elastic.nc", case=cases)),
    }


if use_archive():
    warn_if_archive_source_differs()


def result_datasets(wildcards):
    """Datasets that describe_results lists in results/README.md, namely the FE, contact and track
    datasets, every coupled run (with use_archive the archived copies, of the runs archived) and
    the analysis datasets."""
    runs = expand("results/dynamics/{case}/{model}.nc", case=[*config["cases"], *sweep_cases()], model=["rigid", "elastic"])
    realisations = expand("results/dynamics/{case}/{model}.nc", case=list(realisation_cases()), model=["rigid", "elastic"])
    runs += [run for run in [*DECOMPOSITION_RUNS, *VARIANT_RUNS, *realisations] if run not in runs]
    if use_archive():
        runs = [run for run in runs if f"{ARCHIVE}/{run.removeprefix('results/')}" in archive_manifest()]
    return {
        "stages": stage_input(
            ["results/fem/wheelset_modes.nc", "results/fem/track_modes.nc", "results/contact/geometry.nc", "results/track/receptance.nc",
             *(WEAR_POLYGONS if WEAR else [])]
        ),
        "runs": stage_input(runs),
        "analysis": [
            "results/analysis/harmonic.nc",
            "results/analysis/white_noise.nc",
            "results/analysis/sweep.nc",
            *(["results/analysis/decomposition.nc"] if DECOMPOSITION else []),
            *(["results/analysis/variants.nc"] if VARIANTS else []),
            *(["results/analysis/wheelset_sensitivity.nc"] if SENSITIVITY_CASES else []),
            *(["results/analysis/wear.nc"] if WEAR else []),
        ],
    }


# the wear loop (rules in wear.smk)
def wear_blocks(case):
    """Block datasets of a wear case, in order (config wear.iterations / wear.block)."""
    n_blocks = -(-config["wear"]["iterations"] // config["wear"]["block"])
    return [f"results/wear/{case}/blocks/{block}.nc" for block in range(n_blocks)]


def wear_block_inputs(wildcards):
    """Parameter sets, profiles, the wheelset modes and the block before (block > 0)."""
    inputs = {
        "vehicle": parameter_file("vehicle"),
        "track": parameter_file("track"),
        "contact": parameter_file("contact"),
        "wheelset": parameter_file("wheelset"),
        "wear": parameter_file("wear"),
        "wheel": config["profiles"]["wheel"],
        "rail": config["profiles"]["rail"],
        "wheelset_modes": "results/fem/wheelset_modes.nc",
    }
    block = int(wildcards.block)
    if block > 0:
        inputs["previous"] = f"results/wear/{wildcards.case}/blocks/{block - 1}.nc"
    return inputs


def wear_case(wildcards):
    """Config block of a wear case (config wear.cases)."""
    cases = config.get("wear", {}).get("cases", {})
    if wildcards.case not in cases:
        raise ValueError(f"unknown wear case '{wildcards.case}': expected one of {sorted(cases)} (config wear.cases)")
    return cases[wildcards.case]


# the coupled runs' series (rules in dynamics.smk)
DECOMPOSITION_CASES = analysis_cases(config["analysis"]["decomposition"]["cases"], "analysis.decomposition.cases")
DECOMPOSITION_MODELS = ["rigid", "elastic", "elastic_qs", "elastic_stiff", "elastic_stiff_qs"]
"""Runs of each decomposition case, in the order of analyse_decomposition.DECOMPOSITION_MODELS."""
ENSEMBLE_CASES = [case for case in white_noise_ensemble() if case not in DECOMPOSITION_CASES]
"""White-noise cases whose ensemble is a series of simulate_realisations (one that is also a
decomposition case has its own run in simulate_case_models, its further realisations in
simulate_coupled)."""
SIMULATION_SETTINGS = config["dynamics"]
KERNELS = "results/kernels/compiled.txt"
"""What the compile_kernels job writes: the runs it stepped to fill the kernel cache, with their times."""


def run_entry(case, model, inputs=simulation_inputs):
    """One run of a series job (its ``params: runs``): case name, model, case config and the names
    of the inputs a job of simulate_coupled for it would have (``inputs``, a function of wildcards)."""
    wildcards = types.SimpleNamespace(case=case, model=model)
    return {"case": case, "model": model, "config": case_config(wildcards), "inputs": sorted(inputs(wildcards))}


def series_inputs(runs, inputs=simulation_inputs):
    """The inputs of a series job: those of each of its ``(case, model)`` runs."""
    merged = {}
    for case, model in runs:
        merged.update(inputs(types.SimpleNamespace(case=case, model=model)))
    return merged


def alternatives(names):
    """Wildcard constraint matching exactly one of ``names``."""
    return "|".join(re.escape(name) for name in names)


def realisation_runs(case):
    """Run case names of the ensemble of white-noise ``case``: its own, then ``{case}-seed{seed}``."""
    return white_noise_ensemble()[case]
