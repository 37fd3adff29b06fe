# Reduced reproduction (smoke test of the whole pipeline, a few minutes on 2 cores): the full
# config's stages on coarse settings, one harmonic and one white-noise case of 0.1 s, rigid and
# elastic, a two-speed sweep, the analysis, every figure and both reports. Run from the
# repository root (working directory .test/, outputs in .test/results/):
#   snakemake --profile .test
# Numbers here are numerical settings of a smoke test, not of the study: see
# workflow/config/config.yaml for the study's. Paths are relative to .test/: its links workflow/,
# fem/, dynamics/, analysis/, parameters/ and pipeline/ point at the repository's own, so that the
# paths and the library-source hashes the datasets record are those of a run at the root.

parameters:
  wheelset: results/config/parameters/wheelset_calibrated.yaml
  vehicle: workflow/config/parameters/vehicle_huo2019.yaml
  track: workflow/config/parameters/track_zhai2004.yaml
  contact: workflow/config/parameters/contact_s1002_uic60.yaml
  wear: workflow/config/parameters/wear_jendel2002_usfd.yaml

profiles:
  wheel: workflow/resources/profiles/MBench_S1002_v3.prw
  rail: workflow/resources/profiles/MBench_UIC60_v3.prr

fem:
  wheelset:
    max_frequency: 600.0
    refinement: 1             # the coarsest mesh the schema allows
    n_axle_samples: 41
    attachments: false
    static_correction_modes: [first_bending_vertical, first_bending_lateral]
    calibration:
      parameter_set: workflow/config/parameters/wheelset_crh3_tapered_assumed.yaml
      target_first_bending: 117.0
      target_source: zhong2013
      parameters: [axle_body_diameter, wheel_seat_diameter]
      bounds:
        axle_body_diameter: [0.185, 0.205]
        wheel_seat_diameter: [0.205, 0.225]
  track:
    max_frequency: 600.0
    n_sleepers: 21            # odd: bogie centre above a sleeper
    elements_per_bay: 4

contact_geometry:
  lateral_displacement_max: 0.010
  n_lateral: 101
  conicity_amplitude: 0.003

track:
  receptance:
    n_sleepers: 20
    modes_per_bay: 2
    f_min: 10.0
    f_max: 3000.0
    n_frequency: 400

dynamics:
  time_step: 6.25e-5
  lead_in: 0.1
  output_step: 2.5e-4
  end_margin: 20.0
  track_length: null
  track_window: 65.0
  track_window_shift: 3.0
  track_modes_per_bay: 4
  timoshenko_branches: lower
  residual_compliance: true
  elastic_modes: [first_bending_vertical, first_bending_lateral]
  floor_frequency_factor: 50.0
  wheel_kinematics: fe_tread
  contact_model: multipoint
  wheelset_mass_tolerance: 0.05
  contact_table:
    lateral_half_range: 0.012
    roll_half_range: 0.01
    n_lateral: 241
    n_roll: 11

cases:
  harmonic_v500:
    speed_kmh: 500.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.1
    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  white_noise_v400:
    speed_kmh: 400.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.1
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}

sweep:
  speeds_kmh: [400, 500]
  time_steps: [6.25e-5, 6.25e-5]
  duration: 0.1
  excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  wheelset_mass: vehicle
  resonance_case: harmonic_v500

analysis:
  channel: {wheelset: 1, side: left}
  receptance_position: above_sleeper
  harmonic:
    cases: [harmonic_v500]
    psd: {segment_duration: 0.05, overlap: 0.5, window: hann}
    peaks: {prominence: 1.0, max_peaks: 12}
    max_frequency: 600.0
    passing_harmonics: 8
  white_noise:
    cases: [white_noise_v400]
    ensemble: {seeds: [20130296, 20130297], band: [0.05, 0.95]}   # two realisations
    psd: {segment_duration: 0.05, overlap: 0.5, window: hann}
    peaks: {prominence: 1.0, max_peaks: 12}
    max_frequency: 500.0
  decomposition:                # EW-qs and the stiff floor pair of the harmonic case
    cases: [harmonic_v500]
  wear:
    comparison: {rigid: rw_v300, elastic: ew_v300}
    floor: {rigid: rw_v300, elastic: ews_v300}
    speed_series: {rigid: [rw_v300, rw_v350], elastic: [ew_v300, ew_v350]}
    diameter_series: {rigid: [rw_v300, rw_v350], elastic: [ew_v300, ew_v350]}
    metro: {rigid: rw_v350, elastic: ew_v350}
  figures:
    harmonic_cases: [harmonic_v500]
    passing_periods: 6
    creepage_case: harmonic_v500
    max_frequency: 500.0

# the wear loop: two iterations of one-revolution records, one block each, on five cases (the
# series reuse them: their names only are checked)
wear:
  law: archard
  iterations: 2
  block: 1
  record_revolutions: 1
  output_step: 6.25e-5        # s between samples of a record (5.2 mm at 300 km/h, 1.2 mm at 70; a multiple of the time step)
  passes: 1
  traction_coefficient: 0.03
  max_order: 20
  filter_min_level: -3.0
  points: 512
  initial: {source: levels, level: 0.0, seed: 15}
  step: {max_fraction: 0.2, amplitude_floor: 1.0e-7, max_step: 2.0e+6}
  rim_allowance: 0.03
  distribution: {band_width: null, patch_shape: hertz}
  excitation: {type: harmonic, wavelength: 1.0, amplitude: 0.0}
  wheelset_mass: vehicle
  cases:
    rw_v300: {speed_kmh: 300.0, model: rigid}
    ew_v300: {speed_kmh: 300.0, model: elastic}
    ews_v300: {speed_kmh: 300.0, model: elastic_stiff}
    rw_v350: {speed_kmh: 350.0, model: rigid}
    ew_v350: {speed_kmh: 350.0, model: elastic}

# linear stability at three speeds (rule compute_stability), nonlinear at two (compute_nonlinear_stability)
stability:
  speeds_kmh: [300, 500, 700]
  # two short offset runs (about 6 s each) and a coarse conicity curve
  nonlinear:
    speeds_kmh: [250, 500]
    offsets_mm: [3.0]
    duration: 0.5
    time_step: 1.0e-4
    conicity_amplitude_range_mm: [0.5, 4.0]
    conicity_points: 8
    conicities: [0.2, 0.8]

use_archive: false

# one harmonic case: it is both the reference and the resonance case (ratios of 1)
report:
  reference_cases: [harmonic_v500]
  resonance_cases: [harmonic_v500]
