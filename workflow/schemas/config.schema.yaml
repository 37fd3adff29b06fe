$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the wheelset-dynamics pipeline.
type: object
required: [parameters, profiles, fem, contact_geometry]
properties:
  parameters:
    type: object
    required: [wheelset, vehicle, track, contact]
    additionalProperties: false
    properties:
      wheelset: {type: string, pattern: "\\.yaml$"}
      vehicle: {type: string, pattern: "\\.yaml$"}
      track: {type: string, pattern: "\\.yaml$"}
      contact: {type: string, pattern: "\\.yaml$"}
      wear: {type: string, pattern: "\\.yaml$", description: "wear laws of the wear loop (config wear)"}
  profiles:
    type: object
    required: [wheel, rail]
    additionalProperties: false
    properties:
      wheel: {type: string}
      rail: {type: string}
  fem:
    type: object
    required: [wheelset, track]
    properties:
      wheelset:
        type: object
        required: [max_frequency, refinement, n_axle_samples]
        properties:
          max_frequency: {type: number, exclusiveMinimum: 0}
          refinement: {type: integer, minimum: 1}
          n_axle_samples: {type: integer, minimum: 5}
          attachments: {type: boolean, default: false, description: "rigid brake discs and axle boxes (fem.wheelset.attachments_from_parameters)"}
          static_correction_modes: {type: array, items: {type: string}}
          calibration:
            type: object
            description: "model updating of the wheelset (rule calibrate_wheelset, fem.calibration)"
            required: [parameter_set, target_first_bending, target_source, parameters, bounds]
            additionalProperties: false
            properties:
              parameter_set: {type: string}
              target_first_bending: {type: number, exclusiveMinimum: 0}
              target_source: {type: string}
              parameters: {type: array, items: {type: string}, minItems: 1, maxItems: 2, uniqueItems: true}
              bounds:
                type: object
                additionalProperties: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
      track:
        type: object
        required: [max_frequency, n_sleepers, elements_per_bay]
        properties:
          max_frequency: {type: number, exclusiveMinimum: 0}
          n_sleepers: {type: integer, minimum: 10}
          elements_per_bay: {type: integer, minimum: 2}
  contact_geometry:
    type: object
    required: [lateral_displacement_max, n_lateral, conicity_amplitude]
    properties:
      lateral_displacement_max: {type: number, exclusiveMinimum: 0, maximum: 0.02}
      n_lateral: {type: integer, minimum: 11}
      conicity_amplitude: {type: number, exclusiveMinimum: 0}
  track:
    type: object
    required: [receptance]
    properties:
      receptance:
        type: object
        required: [n_sleepers, modes_per_bay, f_min, f_max, n_frequency]
        additionalProperties: false
        properties:
          n_sleepers: {type: integer, minimum: 10}
          modes_per_bay: {type: integer, minimum: 1}
          f_min: {type: number, exclusiveMinimum: 0}
          f_max: {type: number, exclusiveMinimum: 0}
          n_frequency: {type: integer, minimum: 400}
  dynamics:
    type: object
    required: [time_step, lead_in, output_step, end_margin, track_modes_per_bay, elastic_modes, contact_table]
    properties:
      time_step: {type: number, exclusiveMinimum: 0}
      lead_in: {type: number, exclusiveMinimum: 0}
      floor_frequency_factor: {type: number, minimum: 1}
      wheel_kinematics: {enum: [fe_tread, axle_slope]}
      contact_model: {enum: [multipoint, table], default: table,
                      description: "wheel/rail contact of the time loop (dynamics.simulate.CONTACT_MODELS)"}
      output_step: {type: number, exclusiveMinimum: 0}
      output_dtype: {enum: [float64, float32], default: float64,
                     description: "precision of the recorded samples (dynamics.output.OUTPUT_DTYPES); float32 halves their size"}
      end_margin: {type: number, exclusiveMinimum: 0}
      track_modes_per_bay: {type: integer, minimum: 1}
      timoshenko_branches: {enum: [both, lower]}
      residual_compliance: {type: boolean}
      track_length: {type: [number, "null"], exclusiveMinimum: 0}
      track_window: {type: [number, "null"], exclusiveMinimum: 0, default: null,
                     description: "m; a track section of this length moving with the vehicle (dynamics.track.window); null: the full-length section"}
      track_window_shift: {type: number, exclusiveMinimum: 0, default: 3.0,
                           description: "m the moving section advances per shift, a whole number of sleeper bays"}
      elastic_modes: {type: array, items: {type: string}, minItems: 1}
      gyroscopic: {enum: [none, rigid, rigid_and_elastic], default: rigid,
                   description: "gyroscopic terms of the spinning wheelsets (dynamics.vehicle.Vehicle.gyroscopic_matrix); rigid_and_elastic adds the elastic bending modes' coupling (dynamics.gyroscopic)"}
      wheelset_mass_tolerance: {type: number, exclusiveMinimum: 0, default: 0.05,
                                description: "largest relative difference vehicle - FE wheelset mass for a case taking the mass from the FE dataset"}
      contact_table:
        type: object
        required: [lateral_half_range, roll_half_range, n_lateral, n_roll]
        properties:
          lateral_half_range: {type: number, exclusiveMinimum: 0}
          roll_half_range: {type: number, exclusiveMinimum: 0}
          n_lateral: {type: integer, minimum: 11}
          n_roll: {type: integer, minimum: 3}
  cases:
    type: object
    additionalProperties:
      type: object
      required: [speed_kmh, duration, excitation]
      properties:
        speed_kmh: {type: number, exclusiveMinimum: 0}
        time_step: {type: number, exclusiveMinimum: 0}
        duration: {type: number, exclusiveMinimum: 0}
        wheelset_mass: {enum: [fe, vehicle], default: fe}
        wheelset_mass_tolerance: {type: number, exclusiveMinimum: 0,
                                  description: "the case's bound on the vehicle/FE wheelset mass difference, else dynamics.wheelset_mass_tolerance"}
        wheel_kinematics: {enum: [fe_tread, axle_slope]}
        contact_model: {enum: [multipoint, table]}
        gyroscopic: {enum: [none, rigid, rigid_and_elastic]}
        traction_coefficient: {type: number,
                               description: "driving (> 0) or braking (< 0) torque mu_t W r0 on each wheelset's spin, W its static load (magnitude below the friction coefficient)"}
        elastic_basis:
          type: object
          additionalProperties: false
          properties:
            modes: {type: array, items: {type: string}, minItems: 1}
            static_correction: {type: boolean}
        excitation:
          type: object
          required: [type]
          properties:
            type: {enum: [harmonic, white_noise, spectrum, file]}
  stability:
    type: object
    required: [speeds_kmh]
    additionalProperties: false
    properties:
      speeds_kmh: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1,
                   description: "speeds of the eigenvalue analysis, strictly increasing (checked by dynamics.stability.check_speeds)"}
      rails: {enum: [rigid, flexible], default: rigid,
              description: "rails of the eigenvalue analysis: rigid, or the ballasted track's lateral point stiffness, damping and mass lumped under each wheelset (dynamics.track.lumped)"}
      nonlinear:
        type: object
        required: [speeds_kmh, offsets_mm, duration, time_step, conicity_amplitude_range_mm, conicity_points, conicities]
        additionalProperties: false
        description: "offset runs of rule compute_nonlinear_stability (values checked by its script)"
        properties:
          speeds_kmh: {type: array, items: {type: number}, description: "km/h, strictly increasing"}
          offsets_mm: {type: array, items: {type: number}, description: "mm, initial lateral offset of every wheelset"}
          duration: {type: number, description: "s of simulated time per run"}
          time_step: {type: number, description: "s, integration step"}
          conicity_amplitude_range_mm: {type: array, items: {type: number}, minItems: 2, maxItems: 2,
                                        description: "mm, [min, max] amplitude of the equivalent conicity curve"}
          conicity_points: {type: integer, description: "amplitudes of the curve"}
          conicities: {type: array, items: {type: number},
                       description: "equivalent conicities of the quasi-linear critical speeds, strictly increasing"}
  analysis:
    type: object
    required: [channel, receptance_position, harmonic, white_noise, decomposition, figures]
    additionalProperties: false
    properties:
      channel:
        type: object
        required: [wheelset, side]
        additionalProperties: false
        properties:
          wheelset: {type: integer, minimum: 1, maximum: 4}
          side: {enum: [left, right]}
      receptance_position: {enum: [above_sleeper, mid_span]}
      wear:
        type: object
        description: "comparisons of the wear loop's cases (rule analyse_wear)"
        required: [comparison, floor, speed_series, diameter_series, metro]
        additionalProperties: false
        properties:
          comparison: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: string}, elastic: {type: string}}}
          floor: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: string}, elastic: {type: string}}}
          speed_series: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: array, items: {type: string}, minItems: 2}, elastic: {type: array, items: {type: string}, minItems: 2}}}
          diameter_series: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: array, items: {type: string}, minItems: 2}, elastic: {type: array, items: {type: string}, minItems: 2}}}
          metro: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: string}, elastic: {type: string}}}
          braking: {type: object, required: [rigid, elastic], additionalProperties: false, properties: {rigid: {type: string}, elastic: {type: string}}}
      harmonic:
        type: object
        required: [cases, psd, peaks, max_frequency, passing_harmonics]
        additionalProperties: false
        properties:
          cases: {type: array, items: {type: string}, minItems: 1}
          psd:
            type: object
            required: [segment_duration, overlap, window]
            additionalProperties: false
            properties:
              segment_duration: {type: number, exclusiveMinimum: 0}
              overlap: {type: number, minimum: 0, exclusiveMaximum: 1}
              window: {type: string}
          peaks:
            type: object
            required: [prominence, max_peaks]
            additionalProperties: false
            properties:
              prominence: {type: number, exclusiveMinimum: 0}
              max_peaks: {type: integer, minimum: 1}
          max_frequency: {type: number, exclusiveMinimum: 0}
          passing_harmonics: {type: integer, minimum: 1}
      white_noise:
        type: object
        required: [cases, ensemble, psd, peaks, max_frequency]
        additionalProperties: false
        properties:
          cases: {type: array, items: {type: string}, minItems: 1}
          ensemble:
            type: object
            required: [seeds, band]
            additionalProperties: false
            properties:
              seeds: {type: array, description: "one realisation per seed, the first the cases' own (checked by analysis.ensemble.check_seeds)"}
              band: {type: array, items: {type: number, minimum: 0, maximum: 1}, minItems: 2, maxItems: 2}
          psd:
            type: object
            required: [segment_duration, overlap, window]
            additionalProperties: false
            properties:
              segment_duration: {type: number, exclusiveMinimum: 0}
              overlap: {type: number, minimum: 0, exclusiveMaximum: 1}
              window: {type: string}
          peaks:
            type: object
            required: [prominence, max_peaks]
            additionalProperties: false
            properties:
              prominence: {type: number, exclusiveMinimum: 0}
              max_peaks: {type: integer, minimum: 1}
          max_frequency: {type: number, exclusiveMinimum: 0}
      decomposition:
        type: object
        required: [cases]
        additionalProperties: false
        properties:
          cases: {type: array, items: {type: string}, minItems: 1, uniqueItems: true}
      variants:
        type: object
        required: [case, variants]
        additionalProperties: false
        properties:
          case: {type: string}
          variants:
            type: object
            minProperties: 1
            additionalProperties: {type: object, minProperties: 1}
      figures:
        type: object
        required: [harmonic_cases, passing_periods, creepage_case, max_frequency]
        additionalProperties: false
        properties:
          harmonic_cases: {type: array, items: {type: string}, minItems: 1}
          passing_periods: {type: number, exclusiveMinimum: 0}
          creepage_case: {type: string}
          max_frequency: {type: number, exclusiveMinimum: 0}
  sweep:
    type: object
    required: [speeds_kmh, time_steps, duration, excitation, resonance_case]
    additionalProperties: false
    properties:
      speeds_kmh: {type: array, items: {type: integer, exclusiveMinimum: 0}, minItems: 2, uniqueItems: true}
      time_steps: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2}
      duration: {type: number, exclusiveMinimum: 0}
      wheelset_mass: {enum: [fe, vehicle]}
      excitation:
        type: object
        required: [type, wavelength, amplitude]
        properties:
          type: {const: harmonic}
          wavelength: {type: number, exclusiveMinimum: 0}
          amplitude: {type: number, exclusiveMinimum: 0}
      resonance_case: {type: string}
  wear:
    type: object
    description: "polygonal wear loop (rules wear_block, join_wear_blocks, analyse_wear)"
    required: [law, iterations, block, record_revolutions, output_step, passes, traction_coefficient, max_order,
               filter_min_level, points, initial, step, rim_allowance, distribution, excitation, wheelset_mass, cases]
    additionalProperties: false
    properties:
      law: {enum: [archard, tgamma, none]}
      iterations: {type: integer, minimum: 1}
      block: {type: integer, minimum: 1}
      record_revolutions: {type: integer, minimum: 1}
      output_step: {type: number, exclusiveMinimum: 0}
      passes: {type: integer, minimum: 1}
      traction_coefficient: {type: number, minimum: -0.3, maximum: 0.3, description: "driving (> 0) or braking (< 0) torque / (axle load x r0)"}
      max_order: {type: integer, minimum: 1}
      filter_min_level: {type: number, exclusiveMaximum: 0}
      points: {type: integer, minimum: 16}
      initial:
        type: object
        required: [source]
        additionalProperties: false
        properties:
          source: {enum: [none, levels, file]}
          level: {type: number}
          seed: {type: integer, minimum: 0}
          path: {type: string}
      step:
        type: object
        required: [max_fraction, amplitude_floor, max_step]
        additionalProperties: false
        properties:
          max_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
          amplitude_floor: {type: number, exclusiveMinimum: 0}
          max_step: {type: number, exclusiveMinimum: 0}
      rim_allowance: {type: number, exclusiveMinimum: 0}
      distribution:
        type: object
        required: [band_width, patch_shape]
        additionalProperties: false
        properties:
          band_width: {type: [number, "null"], exclusiveMinimum: 0}
          patch_shape: {enum: [hertz, uniform]}
      excitation: {type: object, required: [type]}
      wheelset_mass: {enum: [fe, vehicle]}
      cases:
        type: object
        additionalProperties:
          type: object
          required: [speed_kmh, model]
          additionalProperties: false
          properties:
            speed_kmh: {type: number, exclusiveMinimum: 0}
            model: {enum: [rigid, elastic, elastic_stiff]}
            wheel_diameter: {type: number, exclusiveMinimum: 0.5, exclusiveMaximum: 1.5}
            traction_coefficient: {type: number, minimum: -0.3, maximum: 0.3, description: "the case's own, else wear.traction_coefficient"}
  use_archive: {enum: [true, false, "true", "false"]}   # --config use_archive=true passes a string
  sensitivity:
    type: object
    required: [wheelset, cases, reference_cases, resonance_cases]
    additionalProperties: false
    properties:
      wheelset: {type: string, pattern: "^workflow/config/parameters/.+\\.yaml$"}
      cases: {type: array, items: {type: string}, minItems: 1, uniqueItems: true}
      reference_cases: {type: array, items: {type: string}, minItems: 1}
      resonance_cases: {type: array, items: {type: string}, minItems: 1}
  report:
    type: object
    required: [reference_cases, resonance_cases]
    additionalProperties: false
    properties:
      reference_cases: {type: array, items: {type: string}, minItems: 1}
      resonance_cases: {type: array, items: {type: string}, minItems: 1}
