# Pipeline configuration: parameter sets, profiles, numerical settings and simulation cases.
# Physical values live in workflow/config/parameters/ (value, units, source); numbers here are
# numerical settings only. Validated against workflow/schemas/config.schema.yaml at start.

parameters:
  # the study's cases use the wheelset calibrated to the study's first bending frequency (rule
  # calibrate_wheelset, fem.wheelset.calibration below); the documented 92.7 Hz set stays
  # selectable: wheelset: workflow/config/parameters/wheelset_crh3_assumed.yaml
  wheelset: results/config/parameters/wheelset_calibrated.yaml
  vehicle: workflow/config/parameters/vehicle_huo2019.yaml
  track: workflow/config/parameters/track_zhai2004.yaml
  contact: workflow/config/parameters/contact_s1002_uic60.yaml
  wear: workflow/config/parameters/wear_jendel2002_usfd.yaml   # wear laws of the wear loop (config wear)

profiles:
  wheel: workflow/resources/profiles/MBench_S1002_v3.prw
  rail: workflow/resources/profiles/MBench_UIC60_v3.prr

fem:
  wheelset:
    max_frequency: 600.0      # Hz, highest free-free mode kept
    refinement: 1             # mesh refinement level of the default mesh
    n_axle_samples: 221       # points along the axle centreline for the mode shapes
    attachments: false        # true: brake discs and axle boxes of the wheelset file as rigid attachments; false: the bare wheelset
    # static correction modes (fem.static_correction) computed against these kept modes; a case
    # selects them with elastic_basis: {modes: <these>, static_correction: true}
    static_correction_modes: [first_bending_vertical, first_bending_lateral]
    # model updating (fem.calibration): the declared parameters of the documented set move together
    # between their bounds until the FE first bending frequency equals the study's
    calibration:
      parameter_set: workflow/config/parameters/wheelset_crh3_tapered_assumed.yaml
      target_first_bending: 117.0     # Hz, FE first bending mode of the study's wheelset
      target_source: zhong2013
      parameters: [axle_body_diameter, wheel_seat_diameter]
      bounds:                         # m
        axle_body_diameter: [0.185, 0.205]
        wheel_seat_diameter: [0.205, 0.225]
  track:
    max_frequency: 600.0      # Hz
    n_sleepers: 61            # sleeper positions; the two end ones are rigid supports (rails pinned), odd: bogie centre above a sleeper
    elements_per_bay: 8       # rail beam elements between two sleepers

contact_geometry:
  lateral_displacement_max: 0.010   # m, functions tabulated on [-max, +max]
  n_lateral: 401
  conicity_amplitude: 0.003         # m, EN 15302 amplitude

track:
  receptance:
    n_sleepers: 66            # 40.2 m section: the receptance points are 20 m from both ends
    modes_per_bay: 4          # sine modes per rail field = modes_per_bay * (n_sleepers + 1)
    f_min: 10.0               # Hz
    f_max: 3000.0             # Hz
    n_frequency: 400          # log-spaced

dynamics:
  # s, default step; a case may set its own (dividing output_step). Set by accuracy, not stability:
  # the DOFs with omega dt > 1 (rail modes above 2.5 kHz at 62.5 us) take their own stiffness
  # implicitly (dynamics.integrate, "Implicit diagonal stiffness"; with a numerical damping 0.05 dt K_ii
  # of their own, "Numerical damping of the filtered DOFs"), the lateral creep damping on the
  # rail head is implicit, and the stepped system's highest frequency (the Hertz spring over the rail
  # modes as stepped) is checked before a run (omega dt = 1.63 of the bound 2 at 62.5 us). Against
  # the scheme before at 6.25 us the forces are within 0.46 % (vertical) and 0.80 % (lateral) RMS of
  # their dynamic part under white noise at 300 km/h, 0.1 % / 0.25 % at 500 km/h harmonic
  # (tests/dynamics/test_time_step.py); at 83.3 us the lateral one is 1.4 %
  time_step: 6.25e-5
  lead_in: 0.2                # s integrated from static equilibrium and discarded from the output
  output_step: 2.5e-4         # s between stored samples (4 kHz)
  output_dtype: float64       # precision of the stored samples; float32 halves their size (7 digits)
  end_margin: 20.0            # m of track before the last and after the first wheelset (no end reflections)
  track_length: null          # m; null: the shortest section for the run (speed x time + vehicle + margins)
  # m; a section of this length moving with the vehicle by track_window_shift (whole sleeper bays),
  # the state remapped (dynamics.track.window); null: the full-length section above. At least the
  # vehicle + 2 end_margin + the shift + the travel between two integrator checks (63.4 m at
  # 500 km/h); 65 m (72 m, 119 sleepers) keeps the wheel/rail forces within 0.07 % (vertical) and
  # 0.25 % (lateral) RMS of their dynamic part against the full-length section (500 km/h harmonic;
  # tests/dynamics/test_track_window.py), DIFF at v / lambda and the sleeper-passing line within 2 %,
  # with a size independent of the duration
  track_window: 65.0
  track_window_shift: 3.0
  track_modes_per_bay: 4      # sine modes per rail field per sleeper bay: the sleeper-passing force converges at 4 (tests/dynamics/test_convergence.py)
  timoshenko_branches: lower  # keep the deflection branch of each vertical rail mode (the shear branch starts at 5.7 kHz)
  residual_compliance: true   # static compliance of the rail modes left out, in series with the Hertz contact
  elastic_modes: [first_bending_vertical, first_bending_lateral]
  # how the elastic wheelset moves its wheels (dynamics.simulate.WHEEL_KINEMATICS): fe_tread, with
  # the FE tread motion at the nominal contact point (the web's flexibility included), or
  # axle_slope, rigid wheels perpendicular to the deformed axle (the study's assumption); a case
  # may set its own
  wheel_kinematics: fe_tread
  # factor on the elastic modes' frequencies of the floor pair (models elastic_stiff and
  # elastic_stiff_qs, dynamics.simulate.WHEELSET_MODELS): the bending dynamics vanish, their
  # difference is the numerical floor of DIFF_dyn = EW - EW-qs. 50: omega dt = 2.30 at 117 Hz and
  # 62.5 us, its stiffness implicit (dynamics.integrate), stepped at 1.43, inside
  # dynamics.simulate.MODAL_STEP_LIMIT = 1.6 (x 100 with an explicit stiffness gave omega dt = 1.84
  # at 25 us, where the stiff modes coupled to the contact were measured unstable at 400 km/h)
  floor_frequency_factor: 50.0
  # gyroscopic moments of the spinning wheelsets (dynamics.vehicle.Vehicle.gyroscopic_matrix): rigid,
  # the rigid-body I_y V / r0 coupling of roll and yaw (Zhai 2009), for rigid and elastic wheelsets
  # alike, as the study's model; rigid_and_elastic adds the elastic bending modes' coupling from the
  # FE mode shapes (dynamics.gyroscopic; it splits the 117 Hz pair into whirl branches, 88 and
  # 156 Hz at 500 km/h: the variant gyroscopic_elastic below); none. Recorded in each run; a case
  # may set its own
  gyroscopic: rigid
  # largest relative difference between the vehicle set's wheelset_mass and the FE wheelset's
  # rigid_body_mass for a case that takes the mass from the FE dataset (its default); a case with
  # wheelset_mass: vehicle keeps the vehicle set's values and records both
  wheelset_mass_tolerance: 0.05
  # wheel/rail contact of the time loop (dynamics.simulate.CONTACT_MODELS): multipoint, every local
  # minimum of the wheel/rail gap its own Hertz patch from an online search of the profiles (up to
  # three per wheel: two-point tread/flange contact and the contact-point jumps of S1002/UIC60 1:40
  # without blending); table, one contact point interpolated from the table below. A case may set
  # its own
  contact_model: multipoint
  # admitted relative pose of wheel and rail (both models); the grid of the table model
  contact_table:
    lateral_half_range: 0.012 # m about the centred position
    roll_half_range: 0.01     # rad
    n_lateral: 481
    n_roll: 21

# Simulation cases: speed in km/h (converted to m/s on reading), duration of the output in s,
# excitation as for dynamics.excitation.excitation_from_config (SI units). wheelset_mass: fe
# (default) takes the rigid-body wheelset mass and inertias from the FE dataset, vehicle those of
# the vehicle set. The study's cases keep the vehicle set's (huo2019: 2200 kg), as the calibrated
# FE wheelset has 1168 kg bare (1600-1730 kg with the assumed discs and axle boxes): the runs
# record both values and their difference.
cases:
  harmonic_v200:
    speed_kmh: 200.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 1.0
    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  harmonic_v300:
    speed_kmh: 300.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 1.0
    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  harmonic_v400:
    speed_kmh: 400.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 1.0
    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  harmonic_v500:
    speed_kmh: 500.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 1.0
    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  # lambda = v / f_bend: 500 km/h passes the harmonic at this model's own FE first bending frequency
  resonance_v500:
    speed_kmh: 500.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 1.0
    excitation: {type: harmonic, wavelength: first_bending, amplitude: 5.0e-5}
  # white-noise roughness 0-500 Hz, identical on both rails, same realisation for rigid and
  # elastic runs; level: one-sided spatial PSD in m2/(cycle/m), assumed (the study gives none):
  # 1e-10 gives an RMS of 25 um over the band at 300 km/h. Each case is one realisation (its
  # seed) of an ensemble (analysis.white_noise.ensemble): 0.5 s of output per realisation
  white_noise_v200:
    speed_kmh: 200.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}
  white_noise_v250:
    speed_kmh: 250.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}
  white_noise_v300:
    speed_kmh: 300.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}
  white_noise_v350:
    speed_kmh: 350.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}
  white_noise_v400:
    speed_kmh: 400.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296}
  # independent roughness on the two rails: an asymmetric excitation that drives the lateral
  # dynamics (the study's 22 Hz bogie oscillation) and shows any lateral instability at once
  white_noise_independent_v300:
    speed_kmh: 300.0
    wheelset_mass: vehicle
    time_step: 6.25e-5
    duration: 0.5
    excitation: {type: white_noise, level: 1.0e-10, max_frequency: 500.0, seed: 20130296, rails: independent}

# Speed sweep (figure 13, rules analyse_sweep and plot_fig13_resonance_sweep): one rigid and one
# elastic run per speed, named sweep_v{speed} (e.g. sweep_v230), built by simulate_coupled like
# the cases above; short records keep the sweep cheap. The lambda = v / f_bend point is the case
# resonance_case.
sweep:
  speeds_kmh: [200, 230, 260, 290, 320, 350, 380, 410, 440, 470, 500]
  # s, one per speed, dividing output_step: 62.5 us at every speed (dynamics.time_step), the lateral
  # creep damping stepped implicitly where the explicit step would be near its bound
  # (dynamics.simulate.EXPLICIT_CREEP_FRACTION)
  time_steps: [6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5, 6.25e-5]
  duration: 0.5               # s of output per run
  excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}
  wheelset_mass: vehicle      # as the study's cases
  resonance_case: resonance_v500

# Linear stability (rule compute_stability): eigenvalues of the vehicle with rigid wheelsets on a
# perfect track (rails below), linearised about steady centred rolling, at each speed (km/h, strictly
# increasing); the critical speed is located between the first two speeds that bracket it.
stability:
  # rails rigid, or laterally flexible: per wheelset lumped rail heads (lateral and roll) fitted to
  # the ballasted track's point receptance (dynamics.track.lumped)
  rails: flexible
  speeds_kmh: [50, 100, 150, 200, 250, 300, 350, 400, 450, 500, 550, 600, 650, 700, 750, 800, 850, 900,
               950, 1000, 1050, 1100, 1150, 1200]
  # Nonlinear stability (rule compute_nonlinear_stability): every wheelset released off centre on
  # rigid perfect rails with the configured contact model (dynamics.contact_model), the coupled
  # model integrated at each speed; a run is a sustained limit cycle when its half peak-to-peak
  # amplitude over the last quarter is at least 0.01 mm (dynamics.stability.AMPLITUDE_FLOOR) and a
  # tenth of that over the second quarter. Cost: about 0.45 s of wall time per second of simulated
  # time with the multi-point contact (one core, the compiled loop on rigid rails), so 8 speeds x 2
  # offsets x 3 s ~ 22 s; 3 s rather than the 4 s of benchmarks/bench_stability.py (200-550 km/h),
  # whose amplitudes 2 s already reproduce to 0.01 mm. The equivalent conicity is computed on
  # amplitudes spaced evenly over the range.
  nonlinear:
    speeds_kmh: [200, 225, 250, 300, 350, 400, 450, 500]  # km/h, strictly increasing
    offsets_mm: [1.0, 3.0]                   # mm, initial lateral offset of every wheelset
    duration: 3.0                            # s of simulated time per run (15 hunting periods at 5 Hz)
    time_step: 1.0e-4                        # s, Zhai's method
    conicity_amplitude_range_mm: [0.1, 8.0]  # mm, amplitudes of the equivalent conicity curve
    conicity_points: 80                      # amplitudes over that range (0.1 mm apart)
    # quasi-linear analysis: the linear critical speed at each equivalent conicity (rigid rails
    # and stability.rails), bracketed on stability.speeds_kmh; strictly increasing, none below the
    # pair's tangent conicity at the centre (0.107; dynamics.stability.ConicityContact)
    conicities: [0.11, 0.125, 0.15, 0.175, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]

# Analysis of the runs (RW rigid, EW elastic wheelset; DIFF = EW - RW) and the study's figures.
# Case names must be simulation cases above.
analysis:
  channel: {wheelset: 1, side: left}     # front wheelset, left wheel
  receptance_position: above_sleeper     # track receptance used for the wheel/track resonance
  harmonic:
    cases: [harmonic_v200, harmonic_v300, harmonic_v400, harmonic_v500, resonance_v500]
    psd: {segment_duration: 0.5, overlap: 0.5, window: hann}   # s, fraction, scipy window: 2 Hz bins, 3 averages of 1 s
    peaks: {prominence: 1.0, max_peaks: 12}                    # decades of the PSD
    max_frequency: 600.0                 # Hz, peaks searched up to here
    passing_harmonics: 8                 # n v / lambda, n = 2 .. 8, labelled as harmonics
  white_noise:
    cases: [white_noise_v200, white_noise_v250, white_noise_v300, white_noise_v350, white_noise_v400,
            white_noise_independent_v300]
    # one RW and one EW run per seed and case (runs {case}-seed{seed}; the first seed is the cases'
    # own): the PSDs are averaged over the realisations, band: quantiles of their spread
    ensemble:
      seeds: [20130296, 20130297, 20130298, 20130299, 20130300, 20130301, 20130302, 20130303]
      band: [0.05, 0.95]
    psd: {segment_duration: 0.25, overlap: 0.5, window: hann}  # s, fraction, scipy window: 4 Hz bins, 3 averages of 0.5 s
    peaks: {prominence: 1.0, max_peaks: 12}                    # decades of the ensemble-mean PSD
    max_frequency: 500.0                 # Hz, the roughness band
  # DIFF = EW - RW split into DIFF_static = EW-qs - RW (operating point) and DIFF_dyn = EW - EW-qs
  # (bending dynamics), with the numerical floor of the stiff pair (dynamics.floor_frequency_factor)
  decomposition:
    cases: [harmonic_v200, harmonic_v300, harmonic_v400, harmonic_v500, resonance_v500]
  # model variants (report table "Model variants"): each switches one modelling choice against the
  # case as configured; EW and EW-qs runs of each, named {case}-{variant}; a variant holds case settings
  variants:
    case: harmonic_v500
    variants:
      axle_slope: {wheel_kinematics: axle_slope}       # the study's rigid wheels perpendicular to the axle
      static_correction:                               # the one-mode basis with its static correction modes
        elastic_basis: {modes: [first_bending_vertical, first_bending_lateral], static_correction: true}
      single_point: {contact_model: table}             # one contact point per wheel from the table (blends across jumps)
      no_gyroscopic: {gyroscopic: none}                # without the spinning wheelsets' gyroscopic terms
      gyroscopic_elastic: {gyroscopic: rigid_and_elastic}  # with the spinning bending modes' gyroscopic terms
      # the rigid-body mass and inertias of the FE wheelset whose modes are used (1168 kg bare)
      # in place of the vehicle set's 2200 kg: the tolerance on their difference is lifted
      consistent_mass: {wheelset_mass: fe, wheelset_mass_tolerance: 1.0}
  # the wear loop's comparisons (rule analyse_wear; names are cases of config wear.cases)
  wear:
    comparison: {rigid: rw_v300, elastic: ew_v300}
    floor: {rigid: rw_v300, elastic: ews_v300}        # EW with its bending modes x50: the difference must vanish
    speed_series: {rigid: [rw_v250, rw_v300, rw_v350], elastic: [ew_v250, ew_v300, ew_v350]}
    diameter_series: {rigid: [rw_v300, rw_d880, rw_d840], elastic: [ew_v300, ew_d880, ew_d840]}
    metro: {rigid: rw_metro, elastic: ew_metro}
    braking: {rigid: rw_v300_braking, elastic: ew_v300_braking}
  figures:
    harmonic_cases: [harmonic_v200, harmonic_v300, harmonic_v400, harmonic_v500]
    passing_periods: 6                   # time histories: the last 6 passing periods (6 wavelengths of track)
    creepage_case: harmonic_v500
    max_frequency: 500.0                 # Hz, upper limit of the spectra plotted

# Rebuild the analysis, figures and report from results/archive/ (compact, checksummed copies of
# the FE, track, contact and dynamics datasets, rule build_archive) instead of computing those
# stages: snakemake --cores 2 --config use_archive=true
use_archive: false

# Reproduction report results/report.md (+ .html): the study's statements against this pipeline.
report:
  # The study compares its resonance at 500 km/h with 200-400 km/h. With the calibrated 117 Hz
  # wheelset the 1.18 m harmonic meets the bending frequency at 497 km/h, so the references are the
  # study's: 200, 300 and 400 km/h (v / lambda = 47-94 Hz).
  reference_cases: [harmonic_v200, harmonic_v300, harmonic_v400]
  resonance_cases: [harmonic_v500, resonance_v500]   # the study's resonance at 1.18 m, and v / lambda = f_bend at 500 km/h

# Sensitivity to the wheelset (report section "Sensitivity to the wheelset"): the harmonic cases
# rerun with the elastic wheelset of the documented, uncalibrated set (first bending 92.7 Hz, the
# 1.18 m harmonic meets it at 394 km/h), against the same RW runs: with wheelset_mass: vehicle and a
# fixed wavelength the rigid run does not depend on the FE wheelset. Runs under
# results/dynamics/wheelset_sensitivity/, modes in results/fem/wheelset_sensitivity/.
sensitivity:
  wheelset: workflow/config/parameters/wheelset_crh3_assumed.yaml
  cases: [harmonic_v200, harmonic_v300, harmonic_v400, harmonic_v500]
  reference_cases: [harmonic_v200, harmonic_v300]    # below this set's resonance
  resonance_cases: [harmonic_v400]                   # v / lambda = 94.2 Hz, 1.6 % above 92.7 Hz

# Polygonal wear of the wheels (rules wear_block, join_wear_blocks, analyse_wear; target `wear`):
# the multi-timescale loop of wear.loop. Each iteration runs the coupled model over
# record_revolutions whole wheel revolutions after dynamics.lead_in, with the eight wheels'
# out-of-roundness (orders 1..max_order, seen through the contact filter) and random wheel angles,
# distributes the wear of the records around each circumference and applies it over one adaptive
# wear step; blocks of `block` iterations are one rule each (an interrupted loop resumes with the
# block it was in). Perfectly smooth rails: the wheels' own out-of-roundness and the sleepers are
# the excitation.
wear:
  law: archard                # archard (Jendel wear map) | tgamma (USFD T-gamma function) | none (wear switched off)
  iterations: 12
  # iterations per job (rule wear_block): here a case's whole loop, about 20 s (each block costs
  # about 3.5 s more: Python, the kernels, the round wheels' build, the files); a long loop in
  # several, each resumed from the one before
  block: 12
  record_revolutions: 6       # whole wheel revolutions of output per record
  output_step: 6.25e-5        # s between samples of a record (5.2 mm at 300 km/h, 1.2 mm at 70; a multiple of the time step)
  passes: 1                   # records per iteration, each from its own random wheel angles
  # driving torque per wheelset / (axle load x r0): the mean longitudinal creepage of a powered
  # axle at constant speed, without which a tangent track wears only through the fluctuating
  # creepages (assumed: 0.03 ~ 4.5 kN per 140 kN axle, the running resistance of a high-speed
  # train near 300 km/h shared over its powered axles)
  traction_coefficient: 0.03
  max_order: 40
  filter_min_level: -3.0      # dB: max_order must keep the contact filter (wear.filter) at or above this
  points: 2048                # wear grid around the circumference
  initial: {source: levels, level: 0.0, seed: 15}   # dB re 1 um rms at every order, phases seeded per wheel
  step:
    max_fraction: 0.2         # largest change of any order's amplitude per step
    amplitude_floor: 1.0e-7   # m: orders below it may change by max_fraction of it
    max_step: 2.0e+6          # m, 2000 km
  rim_allowance: 0.03         # m of radius a wheel may lose (920 mm new, 860 mm at its limit: assumed)
  distribution: {band_width: null, patch_shape: hertz}   # null: each sample's patch width 2b
  excitation: {type: harmonic, wavelength: 1.0, amplitude: 0.0}   # perfectly smooth rails
  wheelset_mass: vehicle      # the vehicle set's rigid-body wheelset, as the study's cases
  # (a) RW vs EW at 300 km/h, 920 mm; the floor pair: EW with its bending modes x50 (elastic_stiff),
  # where the bending dynamics vanish; (b) speeds 250/300/350; (c) diameters 920/880/840 mm;
  # (d) a metro-style case: 70 km/h, 840 mm wheels, on this vehicle, track and wheelset (the
  # pipeline has no metro parameter sets)
  cases:
    rw_v300: {speed_kmh: 300.0, model: rigid}
    ew_v300: {speed_kmh: 300.0, model: elastic}
    ews_v300: {speed_kmh: 300.0, model: elastic_stiff}
    rw_v250: {speed_kmh: 250.0, model: rigid}
    ew_v250: {speed_kmh: 250.0, model: elastic}
    rw_v350: {speed_kmh: 350.0, model: rigid}
    ew_v350: {speed_kmh: 350.0, model: elastic}
    rw_d880: {speed_kmh: 300.0, model: rigid, wheel_diameter: 0.88}
    ew_d880: {speed_kmh: 300.0, model: elastic, wheel_diameter: 0.88}
    rw_d840: {speed_kmh: 300.0, model: rigid, wheel_diameter: 0.84}
    ew_d840: {speed_kmh: 300.0, model: elastic, wheel_diameter: 0.84}
    rw_metro: {speed_kmh: 70.0, model: rigid, wheel_diameter: 0.84}
    ew_metro: {speed_kmh: 70.0, model: elastic, wheel_diameter: 0.84}
    # (e) the mechanism's sign: the same wheels braked (mu_t = -0.03) instead of driven
    rw_v300_braking: {speed_kmh: 300.0, model: rigid, traction_coefficient: -0.03}
    ew_v300_braking: {speed_kmh: 300.0, model: elastic, traction_coefficient: -0.03}
