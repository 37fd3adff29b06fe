"""Analysis stage: harmonic and white-noise datasets, figures 7-11, bad inputs (synthetic runs)."""

import logging
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from parameters import load_parameter_set
from tests.scripts import load_script

analyse_harmonic = load_script("analyse_harmonic")
analyse_sweep = load_script("analyse_sweep")
build_archive = load_script("build_archive")
analyse_white_noise = load_script("analyse_white_noise")
plot_fig07_vertical_force = load_script("plot_fig07_vertical_force")
plot_fig08_force_psd = load_script("plot_fig08_force_psd")
plot_fig09_contact_position = load_script("plot_fig09_contact_position")
plot_fig10_lateral_creepage = load_script("plot_fig10_lateral_creepage")
plot_fig11_white_noise_spectra = load_script("plot_fig11_white_noise_spectra")
plot_fig13_resonance_sweep = load_script("plot_fig13_resonance_sweep")

REPOSITORY = Path(__file__).resolve().parents[2]
DT = 2.5e-4  # s, output step of the pipeline's runs
WAVELENGTH = 1.18  # m
BENDING = 92.0  # Hz, first bending frequency of the synthetic wheelset modes
TRACK_MODES = (374.0, 390.0)  # Hz, bogie-related track modes of the synthetic track modes
K_TRACK, ETA, K_HERTZ = 5.0e7, 0.3, 1.2e9  # N/m, 1, N/m: spring-damper track, Hertz spring
SLEEPER_SPACING = load_parameter_set(REPOSITORY / "workflow/config/parameters/track_zhai2004.yaml")["sleeper_spacing"]
WHEEL_MASS = load_parameter_set(REPOSITORY / "workflow/config/parameters/vehicle_huo2019.yaml")["wheelset_mass"] / 2

HARMONIC = {
    "channel": {"wheelset": 1, "side": "left"},
    "receptance_position": "above_sleeper",
    "psd": {"segment_duration": 0.5, "overlap": 0.5, "window": "hann"},
    "peaks": {"prominence": 1.0, "max_peaks": 12},
    "max_frequency": 600.0,
    "passing_harmonics": 3,
}
SEEDS = [11, 12, 13, 14]
WHITE_NOISE = {
    "channel": {"wheelset": 1, "side": "left"},
    "receptance_position": "above_sleeper",
    "ensemble": {"seeds": SEEDS, "band": [0.05, 0.95]},
    "psd": {"segment_duration": 0.5, "overlap": 0.5, "window": "hann"},
    "peaks": {"prominence": 1.0, "max_peaks": 12},
    "max_frequency": 500.0,
}


def closed_form_resonance():
    """Peak of |P/r| for a mass on k_H in series with k_t (1 + i eta): omega^2 = |k|^2 / (m k')."""
    k = 1 / (1 / K_HERTZ + 1 / (K_TRACK * (1 + 1j * ETA)))
    return np.sqrt(abs(k) ** 2 / (WHEEL_MASS * k.real)) / (2 * np.pi)


@pytest.fixture(scope="module")
def model_inputs(tmp_path_factory):
    """Synthetic wheelset modes, track modes and receptance, plus the repository's parameter files."""
    root = tmp_path_factory.mktemp("models")
    labels = ["rigid_vertical_translation", "torsion", "first_bending_vertical", "first_bending_lateral"]
    xr.Dataset(
        {"frequency": ("mode", [0.0, 80.0, BENDING, BENDING], {"units": "Hz"})},
        coords={"mode": np.arange(4), "label": ("mode", labels)},
    ).to_netcdf(root / "wheelset_modes.nc")
    f_modes = np.array([36.0, 200.0, *TRACK_MODES, 500.0])  # Hz
    energy = np.array([[0.2, 0.6], [0.0, 0.0], [0.005, 0.005], [0.01, 0.01], [0.0, 0.0]])  # frame, wheelset
    xr.Dataset(
        {
            "frequency": ("mode", f_modes),
            "mirror_symmetry": ("mode", [1.0, 1.0, 1.0, -1.0, 1.0]),
            "energy_fraction": (("mode", "subsystem"), energy),
            "hertz_stiffness": ((), K_HERTZ),
        },
        coords={"mode": np.arange(5), "subsystem": ["frame", "wheelset"]},
    ).to_netcdf(root / "track_modes.nc")
    f = np.geomspace(10.0, 3000.0, 400)
    alpha = np.full((f.size, 2), 1 / (K_TRACK * (1 + 1j * ETA)))
    xr.Dataset(
        {
            "receptance_magnitude": (("frequency", "position"), np.abs(alpha)),
            "receptance_phase": (("frequency", "position"), np.angle(alpha)),
        },
        coords={"frequency": f, "position": ["above_sleeper", "mid_span"]},
    ).to_netcdf(root / "receptance.nc")
    params = REPOSITORY / "workflow" / "config" / "parameters"
    return {
        "wheelset_modes": root / "wheelset_modes.nc",
        "track_modes": root / "track_modes.nc",
        "receptance": root / "receptance.nc",
        "track": params / "track_zhai2004.yaml",
        "vehicle": params / "vehicle_huo2019.yaml",
    }


def write_run(path, model, excitation, speed, vertical, lateral, t0=0.2, **attrs):
    """A run file in the format of simulate_coupled: forces etc. on (time, wheelset, side)."""
    n = vertical.size
    t = t0 + DT * np.arange(n)

    def channels(x):
        return np.broadcast_to(x[:, None, None], (n, 4, 2)).copy()

    ds = xr.Dataset(
        {
            "vertical_force": (
                ("time", "wheelset", "side"),
                channels(vertical),
                {"units": "N", "long_name": "vertical force"},
            ),
            "lateral_force": (
                ("time", "wheelset", "side"),
                channels(lateral),
                {"units": "N", "long_name": "lateral force"},
            ),
            "wheel_contact_y": (
                ("time", "wheelset", "side"),
                channels(3e-3 + 1e-8 * vertical),
                {"units": "m", "long_name": "contact position on the wheel"},
            ),
            "creepage_lateral": (
                ("time", "wheelset", "side"),
                channels(1e-10 * lateral),
                {"units": "1", "long_name": "lateral creepage"},
            ),
        },
        coords={"time": ("time", t, {"units": "s"}), "wheelset": [1, 2, 3, 4], "side": ["left", "right"]},
        attrs={
            "model": model,
            "excitation": excitation,
            "speed": speed,
            "output_step": DT,
            "static_wheel_load": 6.0e4,
            "excitation_wavelength": WAVELENGTH if excitation == "harmonic" else 0.0,
            **attrs,
        },
    )
    ds.to_netcdf(path)
    return path


def harmonic_runs(root, speeds_kmh, bending_amplitude=300.0, seed=1):
    """RW: static load + sinusoid at v / lambda + noise; EW: the same plus a line at the bending frequency."""
    rng = np.random.default_rng(seed)
    t = DT * np.arange(4000)  # 1 s
    runs = {}
    for kmh in speeds_kmh:
        v = kmh / 3.6
        rigid = 6.0e4 + 8.0e3 * np.sin(2 * np.pi * v / WAVELENGTH * t) + 10.0 * rng.standard_normal(t.size)
        elastic = rigid + bending_amplitude * np.sin(2 * np.pi * BENDING * t + 0.4)
        lateral = 400.0 + 50.0 * np.sin(2 * np.pi * v / WAVELENGTH * t)
        case = f"harmonic_v{kmh}"
        runs[case] = {
            m: write_run(root / f"{case}_{m}.nc", m, "harmonic", v, x, lateral)
            for m, x in (("rigid", rigid), ("elastic", elastic))
        }
    return runs


def run_harmonic(tmp_path, model_inputs, runs, **settings):
    settings = {**HARMONIC, "cases": list(runs), **settings}
    output = tmp_path / "harmonic.nc"
    analyse_harmonic.main(runs, model_inputs, output, settings, tmp_path / "harmonic.log")
    return xr.load_dataset(output)


def assert_described(ds):
    # every variable and numeric coordinate is self-describing
    for name, var in ds.variables.items():
        assert "long_name" in var.attrs, name
        if var.dtype.kind == "f":
            assert "units" in var.attrs, name


@pytest.fixture(scope="module")
def harmonic(tmp_path_factory, model_inputs):
    root = tmp_path_factory.mktemp("harmonic")
    runs = harmonic_runs(root, (200, 300, 400, 500))
    return runs, run_harmonic(root, model_inputs, runs)


def test_harmonic_psd_peak_at_passing_frequency(harmonic):
    _, ds = harmonic
    df = ds.vertical_force_psd.attrs["frequency_resolution"]
    assert df == pytest.approx(2.0)  # 0.5 s segments
    for case in ds.case.values:
        c = ds.sel(case=case)
        f1 = float(c.speed) / WAVELENGTH
        G = c.vertical_force_psd.sel(model="rigid")
        # the highest PSD value lies on the bin nearest v / lambda (a line is within half a bin)
        assert abs(float(G.frequency[int(np.argmax(G.values))]) - f1) <= df / 2
        table = c.sel(spectrum="rigid")
        labels = table.peak_label.values.tolist()
        k = labels.index("v/lambda (irregularity passing)")
        assert abs(float(table.peak_frequency[k]) - f1) <= df / 2
        assert float(table.peak_known_frequency[k]) == pytest.approx(f1, rel=1e-12)
        # DIFF = EW - RW is the bending line only: its highest peak is labelled with it
        diff = c.sel(spectrum="difference")
        top = int(np.nanargmax(diff.peak_value.values))
        assert diff.peak_label.values[top] == "wheelset first bending"
        # a sampled sinusoid misses its crest by at most 1 - cos(pi f dt) = 0.03 % at 92 Hz
        assert float(c.difference_amplitude) == pytest.approx(300.0, rel=1e-3)
        # 8 kN line plus 10 N noise: the half peak-to-peak of the rigid force is 8 kN within ~4 sigma of noise
        assert float(c.vertical_force_amplitude.sel(model="rigid")) == pytest.approx(8.0e3, abs=50.0)


def test_known_frequencies_come_from_the_models(harmonic):
    _, ds = harmonic
    c = ds.sel(case="harmonic_v300")
    known = dict(zip(c.known.values.tolist(), c.known_frequency.values.tolist()))
    v = 300 / 3.6
    assert known["v/d (sleeper passing)"] == pytest.approx(v / SLEEPER_SPACING, rel=1e-12)
    assert known["2v/d (sleeper passing, 2nd harmonic)"] == pytest.approx(2 * v / SLEEPER_SPACING, rel=1e-12)
    assert known["3v/lambda (irregularity passing, harmonic 3)"] == pytest.approx(3 * v / WAVELENGTH, rel=1e-12)
    assert known["wheelset first bending"] == BENDING
    # the two bogie-related track modes nearest 380 Hz (mode 200 Hz has no bogie energy)
    assert known["track mode, rails symmetric"] == TRACK_MODES[0]
    assert known["track mode, rails antisymmetric"] == TRACK_MODES[1]
    # 400 log-spaced points (1.4 % apart), parabolic refinement: measured 1.6e-4, bound 1e-3
    assert known["wheel/track resonance"] == pytest.approx(closed_form_resonance(), rel=1e-3)
    assert float(ds.wheel_track_mode) == 36.0  # lowest mode with >= half its energy in the wheelsets
    assert float(ds.wheel_mass) == WHEEL_MASS


def test_harmonic_dataset_attributes(harmonic):
    _, ds = harmonic
    assert_described(ds)
    assert ds.vertical_force_psd.attrs["units"] == "N2 Hz-1"
    assert ds.vertical_force_psd.attrs["window"] == "hann"
    assert ds.vertical_force_psd.attrs["overlap"] == 0.5
    assert ds.vertical_force_psd.attrs["number_of_averages"] == 3  # (4000 - 2000) // 1000 + 1
    assert ds.attrs["psd_segment_duration"] == 0.5
    assert "rule analyse_harmonic" in ds.attrs["source"] and ds.attrs["config_sha256"]


def test_identical_runs_give_zero_difference(tmp_path, model_inputs):
    runs = harmonic_runs(tmp_path, (300,), bending_amplitude=0.0)
    ds = run_harmonic(tmp_path, model_inputs, runs)
    assert np.all(ds.vertical_force_difference.values == 0.0)
    assert float(ds.difference_amplitude[0]) == 0.0 and float(ds.difference_rms[0]) == 0.0
    assert np.all(ds.vertical_force_difference_psd.values == 0.0)
    assert ds.peak_label.sel(spectrum="difference").values.tolist()[0] == [""] * 12  # no peaks


def test_case_not_simulated_is_named(tmp_path, model_inputs):
    runs = harmonic_runs(tmp_path, (300,))
    with pytest.raises(ValueError, match=r"analysis\.harmonic\.cases.*harmonic_v999.*not simulated"):
        run_harmonic(tmp_path, model_inputs, runs, cases=["harmonic_v300", "harmonic_v999"])


def test_psd_segment_longer_than_record_names_case_and_setting(tmp_path, model_inputs):
    runs = harmonic_runs(tmp_path, (300,))
    with pytest.raises(ValueError, match=r"case harmonic_v300, analysis\.harmonic\.psd: segment_duration = 2\.0 s"):
        run_harmonic(tmp_path, model_inputs, runs, psd={"segment_duration": 2.0, "overlap": 0.5, "window": "hann"})


NOISE_VERTICAL, NOISE_LATERAL, SLEEPER_LINE, BENDING_LINE = 20.0, 5.0, 2.0e3, 400.0  # N


def white_noise_runs(root, seeds=SEEDS, speeds=(60.0, 90.0), n=4000):
    """Per case, one RW and EW run per seed (1 s): a line at v/d (vertical) and at the bending
    frequency (lateral, EW only) over Gaussian noise drawn from the seed."""
    t = DT * np.arange(n)
    runs = {}
    for v in speeds:  # m/s: v/d = 100 Hz and 150 Hz, bin frequencies
        case = f"white_noise_{v:.0f}"
        runs[case] = {"rigid": [], "elastic": []}
        for seed in seeds:
            rng = np.random.default_rng(seed)
            vertical = (
                6.0e4
                + SLEEPER_LINE * np.sin(2 * np.pi * v / SLEEPER_SPACING * t)
                + NOISE_VERTICAL * rng.standard_normal(t.size)
            )
            lateral = NOISE_LATERAL * rng.standard_normal(t.size)
            for model, extra in (("rigid", 0.0), ("elastic", BENDING_LINE * np.sin(2 * np.pi * BENDING * t))):
                path = root / f"{case}_s{seed}_{model}.nc"
                runs[case][model].append(
                    write_run(path, model, "white_noise", v, vertical, lateral + extra, excitation_seed=seed)
                )
    return runs


@pytest.fixture(scope="module")
def white_noise(tmp_path_factory, model_inputs):
    root = tmp_path_factory.mktemp("white_noise")
    runs = white_noise_runs(root)
    settings = {**WHITE_NOISE, "cases": list(runs)}
    analyse_white_noise.main(runs, model_inputs, root / "white_noise.nc", settings, root / "wn.log")
    return runs, root / "white_noise.nc"


def test_white_noise_ensemble_psds_and_peak_labels(white_noise):
    _, path = white_noise
    ds = xr.load_dataset(path)
    assert_described(ds)
    psd = ds.vertical_force_psd
    assert psd.attrs["units"] == "N2 Hz-1"
    # 1 s records, 0.5 s Hann segments at 50 %: 3 segments of nu = 36 * 9 / 56 each; 4 seeds add
    nu = 36 * 3**2 / (19 * 3 - 1)
    assert psd.attrs["realisation_degrees_of_freedom"] == pytest.approx(nu)
    assert psd.attrs["degrees_of_freedom"] == pytest.approx(len(SEEDS) * nu)
    assert ds.realisation.values.tolist() == SEEDS and ds.attrs["ensemble_size"] == len(SEEDS)
    df = float(ds.frequency[1] - ds.frequency[0])
    for case in ds.case.values:
        c = ds.sel(case=case)
        f_sleeper = float(c.speed) / SLEEPER_SPACING
        G = c.vertical_force_psd.sel(model="rigid")
        # the line's power A^2 / 2 sits within the Hann main lobe (+-2 bins)
        lobe = G.sel(frequency=slice(f_sleeper - 2.5 * df, f_sleeper + 2.5 * df)).sum() * df
        assert float(lobe) == pytest.approx(SLEEPER_LINE**2 / 2, rel=0.01)
        # the RW lateral force is white: G = 2 sigma^2 dt, the mean over 200-500 Hz within 3 %
        level = c.lateral_force_psd.sel(model="rigid", frequency=slice(200.0, 500.0)).mean()
        assert float(level) == pytest.approx(2 * NOISE_LATERAL**2 * DT, rel=0.03)
        # the mean lies inside the spread of the realisations, the spread is that of chi-square scatter
        band = c.lateral_force_psd_band.sel(model="rigid")
        mean = c.lateral_force_psd.sel(model="rigid")
        assert np.all(band.isel(quantile=0) <= mean) and np.all(mean <= band.isel(quantile=-1))
        single = c.lateral_force_psd_realisation.sel(model="rigid", frequency=slice(200.0, 500.0))
        assert float(single.std("realisation").mean() / level) == pytest.approx(np.sqrt(2 / nu), rel=0.25)
        assert "v/d (sleeper passing)" in c.sel(force="vertical", model="rigid").peak_label.values.tolist()
        lateral = c.sel(force="lateral", model="elastic")
        top = int(np.nanargmax(lateral.peak_value.values))
        assert lateral.peak_label.values[top] == "wheelset first bending"
        assert str(c.rails.values) == "identical"
    assert "v/lambda (irregularity passing)" not in ds.known.values.tolist()  # no wavelength under white noise


def test_white_noise_ensemble_mean_of_one_realisation_is_its_psd(tmp_path, model_inputs, white_noise):
    runs, path = white_noise
    one = {c: {m: paths[:1] for m, paths in r.items()} for c, r in runs.items()}
    settings = {**WHITE_NOISE, "cases": list(runs), "ensemble": {"seeds": SEEDS[:1], "band": [0.05, 0.95]}}
    analyse_white_noise.main(one, model_inputs, tmp_path / "one.nc", settings, tmp_path / "wn.log")
    single, ensemble = xr.load_dataset(tmp_path / "one.nc"), xr.load_dataset(path)
    np.testing.assert_allclose(
        single.vertical_force_psd.values,
        ensemble.vertical_force_psd_realisation.sel(realisation=SEEDS[0]).values,
        rtol=1e-12,
    )


@pytest.mark.parametrize(
    "seeds, message",
    [
        ([], r"ensemble\.seeds: ensemble size 0, expected at least one seed"),
        ([11, 12, 11], r"ensemble\.seeds: seeds \[11\] appear more than once"),
    ],
)
def test_white_noise_ensemble_bad_seeds_are_refused(tmp_path, model_inputs, white_noise, seeds, message):
    runs, _ = white_noise
    settings = {**WHITE_NOISE, "cases": list(runs), "ensemble": {"seeds": seeds, "band": [0.05, 0.95]}}
    with pytest.raises(ValueError, match=message):
        analyse_white_noise.main(runs, model_inputs, tmp_path / "wn.nc", settings, tmp_path / "wn.log")
    assert not (tmp_path / "wn.nc").exists()


def test_white_noise_run_of_another_seed_is_named(tmp_path, model_inputs, white_noise):
    runs, _ = white_noise
    swapped = {c: {m: paths[::-1] for m, paths in r.items()} for c, r in runs.items()}
    with pytest.raises(ValueError, match=r"case white_noise_60 \(rigid\): .* was run with seed 14, expected 11"):
        analyse_white_noise.main(
            swapped, model_inputs, tmp_path / "wn.nc", {**WHITE_NOISE, "cases": list(runs)}, tmp_path / "wn.log"
        )


def test_white_noise_requires_white_noise_runs(tmp_path, model_inputs):
    runs = harmonic_runs(tmp_path, (300,))
    runs = {c: {m: [p] for m, p in r.items()} for c, r in runs.items()}
    settings = {**WHITE_NOISE, "cases": list(runs), "ensemble": {"seeds": [1], "band": [0.05, 0.95]}}
    with pytest.raises(ValueError, match=r"case harmonic_v300 \(rigid\): excitation is 'harmonic'"):
        analyse_white_noise.main(runs, model_inputs, tmp_path / "wn.nc", settings, tmp_path / "wn.log")


def figure_files(path):
    return [path.with_suffix(s) for s in (".png", ".pdf", ".nc")]


def test_figures_written_with_their_data(tmp_path, harmonic, white_noise):
    runs, ds = harmonic
    harmonic_path = tmp_path / "harmonic.nc"
    ds.to_netcdf(harmonic_path)
    cases = ["harmonic_v200", "harmonic_v300", "harmonic_v400", "harmonic_v500"]
    log = tmp_path / "figures.log"
    out = {n: tmp_path / f"fig{n}.png" for n in ("07", "08", "09", "10", "11")}
    plot_fig07_vertical_force.main(harmonic_path, out["07"], cases, 6, log)
    plot_fig08_force_psd.main(harmonic_path, out["08"], cases, 500.0, log)
    plot_fig09_contact_position.main(runs, out["09"], cases, 1, 6, log)
    plot_fig10_lateral_creepage.main(runs, out["10"], "harmonic_v500", 1, 6, log)
    plot_fig11_white_noise_spectra.main(white_noise[1], out["11"], 500.0, log)
    logging.shutdown()
    for path in out.values():
        for file in figure_files(path):
            assert file.stat().st_size > 0, file
    # fig07 shows the last 6 passing periods: 6 lambda / v, within one sample
    fig07 = xr.load_dataset(out["07"].with_suffix(".nc"))
    for case in cases:
        c = fig07.sel(case=case)
        t = c.time.values[np.isfinite(c.vertical_force_difference.values)]
        assert t[-1] - t[0] == pytest.approx(6 * WAVELENGTH / float(c.speed), abs=DT)
    fig09 = xr.load_dataset(out["09"].with_suffix(".nc"))
    assert fig09.wheel_contact_y.attrs["units"] == "m"
    assert set(fig09.model.values) == {"rigid", "elastic"} and set(fig09.side.values) == {"left", "right"}
    fig08 = xr.load_dataset(out["08"].with_suffix(".nc"))
    assert float(fig08.frequency.max()) <= 500.0


def test_figure_case_missing_from_the_analysis_is_named(tmp_path, harmonic):
    _, ds = harmonic
    path = tmp_path / "harmonic.nc"
    ds.to_netcdf(path)
    with pytest.raises(ValueError, match="harmonic_v250"):
        plot_fig07_vertical_force.main(path, tmp_path / "fig07.png", ["harmonic_v250"], 6, tmp_path / "f.log")


def test_dry_run_names_an_analysis_case_that_is_not_simulated(tmp_path):
    config = tmp_path / "bad.yaml"
    text = (REPOSITORY / "workflow" / "config" / "config.yaml").read_text()
    marker = "cases: [harmonic_v200, harmonic_v300, harmonic_v400, harmonic_v500, resonance_v500]"
    assert marker in text
    config.write_text(text.replace(marker, "cases: [harmonic_v200, harmonic_v600]", 1))  # analysis.harmonic.cases
    # the repository's Snakefile with absolute paths, plus the analysis rules if not yet included
    text = (REPOSITORY / "Snakefile").read_text().replace('"workflow/', f'"{REPOSITORY}/workflow/')
    if "rules/analysis.smk" not in text:
        text = text.replace("\n\nrule all:", f'\ninclude: "{REPOSITORY}/workflow/rules/analysis.smk"\n\n\nrule all:')
    snakefile = tmp_path / "Snakefile"
    snakefile.write_text(text)
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "-n",
            "-s",
            str(snakefile),
            "--configfile",
            str(config),
            "-d",
            str(REPOSITORY),
        ],
        cwd=REPOSITORY,
        capture_output=True,
        text=True,
    )
    assert run.returncode != 0
    assert "harmonic_v600" in run.stdout + run.stderr and "analysis.harmonic.cases" in run.stdout + run.stderr


# Speed sweep (analyse_sweep, figure 13): synthetic runs whose DIFF and bending coordinate carry a
# known component at v / lambda plus a free vibration at the bending frequency.
SWEEP_DIFF = {200: 400.0, 300: 900.0, 500: 600.0}  # N, DIFF component at v / lambda per speed [km/h]
SWEEP_Q = 1.0e-3  # kg1/2 m per kN of DIFF at v / lambda
FREE_DIFF, FREE_Q = 300.0, 2.0e-4  # N, kg1/2 m: free vibration at BENDING


def sweep_run(root, case, kmh, wavelength, diff):
    """Rigid and elastic 0.5 s runs; the elastic one with a modal_coordinate on (time, wheelset, elastic_mode)."""
    v = kmh / 3.6
    f1 = v / wavelength
    t = DT * np.arange(2000)  # 0.5 s, the sweep's record length
    rigid = 6.0e4 + 8.0e3 * np.sin(2 * np.pi * f1 * t)
    elastic = rigid + diff * np.sin(2 * np.pi * f1 * t + 0.7) + FREE_DIFF * np.sin(2 * np.pi * BENDING * t)
    q = 1.0e-3 + SWEEP_Q * diff / 1e3 * np.sin(2 * np.pi * f1 * t + 0.3) + FREE_Q * np.sin(2 * np.pi * BENDING * t)
    paths = {
        m: write_run(root / f"{case}_{m}.nc", m, "harmonic", v, x, 0 * x)
        for m, x in (("rigid", rigid), ("elastic", elastic))
    }
    for model, path in paths.items():
        ds = xr.load_dataset(path)
        ds.attrs["excitation_wavelength"] = wavelength
        if model == "elastic":
            modes = ["first_bending_vertical", "first_bending_lateral"]
            coordinate = np.stack([np.broadcast_to(q[:, None], (t.size, 4)), np.zeros((t.size, 4))], axis=-1)
            ds["modal_coordinate"] = (("time", "wheelset", "elastic_mode"), coordinate, {"units": "kg1/2 m"})
            ds = ds.assign_coords(elastic_mode=modes)
        ds.to_netcdf(path)
    return paths


@pytest.fixture(scope="module")
def sweep(tmp_path_factory, model_inputs):
    root = tmp_path_factory.mktemp("sweep")
    runs = {f"sweep_v{kmh}": sweep_run(root, f"sweep_v{kmh}", kmh, WAVELENGTH, d) for kmh, d in SWEEP_DIFF.items()}
    runs["resonance_v500"] = sweep_run(root, "resonance_v500", 500, 500 / 3.6 / BENDING, 1200.0)
    settings = {
        "cases": [c for c in runs if c.startswith("sweep")],
        "resonance_case": "resonance_v500",
        "channel": {"wheelset": 1, "side": "left"},
    }
    analyse_sweep.main(runs, model_inputs["wheelset_modes"], root / "sweep.nc", settings, root / "sweep.log")
    return root, runs, settings, xr.load_dataset(root / "sweep.nc")


def test_sweep_picks_the_passing_frequency_component(sweep):
    _, _, _, ds = sweep
    for kmh, diff in SWEEP_DIFF.items():
        c = ds.sel(case=f"sweep_v{kmh}")
        f1 = kmh / 3.6 / WAVELENGTH
        assert float(c.passing_frequency) == pytest.approx(f1, rel=1e-12)
        # the free line at BENDING is >= 21 Hz away: it leaks at most FREE / (pi 21 Hz 0.5 s) = 9 N
        # into the fit over 0.5 s, so 2 % of >= 400 N bounds the error
        assert float(c.difference_amplitude) == pytest.approx(diff, rel=0.025)
        assert float(c.bending_amplitude) == pytest.approx(SWEEP_Q * diff / 1e3, rel=0.025)
        # RW and EW at v / lambda: 8 kN, and 8 kN plus DIFF at 0.7 rad phase (law of cosines)
        ew = np.abs(8.0e3 + diff * np.exp(0.7j))
        np.testing.assert_allclose(c.vertical_force_amplitude.values, [8.0e3, ew], rtol=2e-3)  # leakage 9 N in 8 kN
        # half peak-to-peak of the two lines lies between the larger line and their sum
        assert max(diff, FREE_DIFF) * 0.98 < float(c.difference_half_peak_to_peak) <= diff + FREE_DIFF
        # RMS about the mean of two incommensurate sines: sqrt((A^2 + B^2) / 2), 2 % for the partial periods
        expected_rms = np.sqrt(((SWEEP_Q * diff / 1e3) ** 2 + FREE_Q**2) / 2)
        assert float(c.bending_rms) == pytest.approx(expected_rms, rel=0.02)
    # the separate resonance point: v / lambda = f_b, so the fit takes the free line as well (same frequency)
    assert float(ds.resonance_case_passing_frequency) == pytest.approx(BENDING, rel=1e-12)
    assert float(ds.resonance_case_speed_kmh) == pytest.approx(500.0)
    assert float(ds.resonance_case_difference_amplitude) == pytest.approx(
        abs(1200.0 * np.exp(0.7j) + FREE_DIFF), rel=1e-6
    )


def test_sweep_resonance_speed_is_bending_frequency_times_wavelength(sweep):
    _, _, _, ds = sweep
    assert float(ds.bending_frequency) == BENDING
    assert float(ds.resonance_speed) == pytest.approx(BENDING * WAVELENGTH, rel=1e-12)
    assert float(ds.resonance_speed_kmh) == pytest.approx(3.6 * BENDING * WAVELENGTH, rel=1e-12)
    assert_described(ds)


def test_sweep_figure_written_with_its_data(sweep):
    root, _, _, _ = sweep
    out = root / "fig13_resonance_sweep.png"
    plot_fig13_resonance_sweep.main(root / "sweep.nc", out, root / "fig13.log")
    logging.shutdown()
    for file in figure_files(out):
        assert file.stat().st_size > 0, file
    data = xr.load_dataset(out.with_suffix(".nc"))
    assert data.difference_amplitude.attrs["units"] == "N" and data.speed_kmh.attrs["units"] == "km h-1"


def test_sweep_without_modal_coordinate_is_named(tmp_path, model_inputs):
    runs = harmonic_runs(tmp_path, (300,))
    settings = {
        "cases": ["harmonic_v300"],
        "resonance_case": "harmonic_v300",
        "channel": {"wheelset": 1, "side": "left"},
    }
    with pytest.raises(ValueError, match="case harmonic_v300: elastic run has no variable 'modal_coordinate'"):
        analyse_sweep.main(runs, model_inputs["wheelset_modes"], tmp_path / "s.nc", settings, tmp_path / "s.log")


def test_harmonic_amplitude_of_a_pure_cosine_is_exact():
    t = DT * np.arange(1000)
    # exact in floating point: the model c + a cos + b sin contains the signal
    assert analyse_sweep.harmonic_amplitude(t, 3.0 + 2.5 * np.cos(2 * np.pi * 33.3 * t - 1.0), 33.3) == pytest.approx(
        2.5, rel=1e-10
    )
    with pytest.raises(ValueError, match="shorter than one period"):
        analyse_sweep.harmonic_amplitude(t[:10], t[:10], 33.3)


def test_sweep_analysis_of_archived_runs_equals_the_full_analysis(sweep, model_inputs):
    root, runs, settings, full = sweep
    cases = {
        "harmonic": [],
        "white_noise": [],
        "figures": [],
        "creepage": "resonance_v500",
        "sweep": [*settings["cases"], settings["resonance_case"]],
    }
    selection = build_archive.run_selection(cases, settings["channel"])
    assert selection["sweep_v300"] == {
        "variables": ["vertical_force"],
        "sides": ["left"],
        "elastic_variables": ["modal_coordinate"],
    }
    archived = {}
    for case, models in runs.items():
        archived[case] = {}
        for model, path in models.items():
            entry = selection[case]
            variables = entry["variables"] + (entry["elastic_variables"] if model == "elastic" else [])
            with xr.open_dataset(path) as ds:
                small = build_archive.reduce_run(ds.load(), path, variables=variables, wheelset=1, sides=entry["sides"])
            archived[case][model] = root / f"archived_{case}_{model}.nc"
            small.to_netcdf(archived[case][model])
    analyse_sweep.main(archived, model_inputs["wheelset_modes"], root / "archived.nc", settings, root / "a.log")
    small = xr.load_dataset(root / "archived.nc")
    for name in (
        "difference_amplitude",
        "vertical_force_amplitude",
        "bending_amplitude",
        "bending_rms",
        "resonance_speed",
    ):
        xr.testing.assert_identical(small[name].drop_attrs(), full[name].drop_attrs())
