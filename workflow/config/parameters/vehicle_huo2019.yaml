title: >-
  High-speed passenger car: masses, inertias and suspension of Huo & Dai (2019), Table 1 (Set A of
  the reference notes), with the lateral spans and heights from Set C, which Huo & Dai do not
  give. Primary values are per axle box, secondary values per bogie side: an assumed reading of
  Set A, which does not say, so those entries are tagged `assumed` (reason in their note). Huo &
  Dai list no anti-yaw dampers; the yaw dampers (Maxwell elements with a blow-off) are those of
  Set C, one per bogie side (an assumed reading).
entries:
  carbody_mass:                   {value: 34500.0,   units: kg,    status: verified, source: "huo2019 Table 1"}
  carbody_roll_inertia:           {value: 124304.0,  units: kg m2, status: verified, source: "huo2019 Table 1"}
  carbody_pitch_inertia:          {value: 1560400.0, units: kg m2, status: verified, source: "huo2019 Table 1"}
  carbody_yaw_inertia:            {value: 1521000.0, units: kg m2, status: verified, source: "huo2019 Table 1"}
  frame_mass:                     {value: 3500.0,    units: kg,    status: verified, source: "huo2019 Table 1"}
  frame_roll_inertia:             {value: 2522.0,    units: kg m2, status: verified, source: "huo2019 Table 1"}
  frame_pitch_inertia:            {value: 1722.0,    units: kg m2, status: verified, source: "huo2019 Table 1"}
  frame_yaw_inertia:              {value: 3100.0,    units: kg m2, status: verified, source: "huo2019 Table 1"}
  wheelset_mass:                  {value: 2200.0,    units: kg,    status: verified, source: "huo2019 Table 1"}
  wheelset_roll_inertia:          {value: 730.0,     units: kg m2, status: verified, source: "huo2019 Table 1"}
  wheelset_spin_inertia:          {value: 84.0,      units: kg m2, status: verified, source: "huo2019 Table 1"}
  wheelset_yaw_inertia:           {value: 990.0,     units: kg m2, status: verified, source: "huo2019 Table 1"}
  primary_stiffness_longitudinal: {value: 11.68e+6,   units: N m-1, status: assumed, source: "huo2019 Table 1 (Kpx); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per axle box (one spring), an assumed reading (parameter_notes section 1)"}
  primary_stiffness_lateral:      {value: 7.40e+6,    units: N m-1, status: assumed, source: "huo2019 Table 1 (Kpy); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per axle box (one spring), an assumed reading (parameter_notes section 1)"}
  primary_stiffness_vertical:     {value: 1.173e+6,   units: N m-1, status: assumed, source: "huo2019 Table 1 (Kpz); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per axle box (one spring), an assumed reading (parameter_notes section 1)"}
  primary_damping_vertical:       {value: 19.6e+3,    units: N s m-1, status: assumed, source: "huo2019 Table 1 (Cpz); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per axle box (one spring), an assumed reading (parameter_notes section 1)"}
  primary_damping_lateral:        {value: 10.0e+3,    units: N s m-1, status: assumed,  source: "math_probl_eng_2019_7163732 Table 2 (lateral damping of primary suspension)", note: "huo2019 gives no lateral primary damping; value of Set C, another vehicle, which does not say per which element: taken per axle box, an assumed reading"}
  primary_damping_longitudinal:   {value: 0.0,       units: N s m-1, status: assumed,  source: "parameter_notes section 1", note: "no longitudinal primary damper in Sets A-C"}
  secondary_stiffness_longitudinal: {value: 0.179e+6, units: N m-1, status: assumed, source: "huo2019 Table 1 (Ksx); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per bogie side (one spring or damper), an assumed reading (parameter_notes section 1)"}
  secondary_stiffness_lateral:    {value: 0.179e+6,   units: N m-1, status: assumed, source: "huo2019 Table 1 (Ksy); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per bogie side (one spring or damper), an assumed reading (parameter_notes section 1)"}
  secondary_stiffness_vertical:   {value: 0.61e+6,    units: N m-1, status: assumed, source: "huo2019 Table 1 (Ksz); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per bogie side (one spring or damper), an assumed reading (parameter_notes section 1)"}
  secondary_damping_lateral:      {value: 54.8e+3,    units: N s m-1, status: assumed, source: "huo2019 Table 1 (Csy); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per bogie side (one spring or damper), an assumed reading (parameter_notes section 1)"}
  secondary_damping_vertical:     {value: 9.8e+3,     units: N s m-1, status: assumed, source: "huo2019 Table 1 (Csz); parameter_notes section 1", note: "value as printed in huo2019 Table 1; the table does not say per which element, taken per bogie side (one spring or damper), an assumed reading (parameter_notes section 1)"}
  secondary_damping_longitudinal: {value: 0.0,       units: N s m-1, status: assumed,  source: "parameter_notes section 1", note: "no longitudinal secondary damper in Sets A-C"}
  half_bogie_centre_distance:     {value: 8.75,      units: m, status: verified, source: "huo2019 Table 1 (Lc); math_probl_eng_2019_7163732 Table 2"}
  half_wheelbase:                 {value: 1.25,      units: m, status: verified, source: "huo2019 Table 1 (Lt); math_probl_eng_2019_7163732 Table 2"}
  half_primary_spring_span:       {value: 1.0,       units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (half of primary spring arm)"}
  half_secondary_spring_span:     {value: 1.23,      units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (half of secondary spring arm)"}
  carbody_cog_above_secondary:    {value: 0.852,     units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (car body centre of gravity to secondary suspension)"}
  secondary_above_frame_cog:      {value: 0.162,     units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (bogie frame centre of gravity to secondary suspension)"}
  frame_cog_above_axle:           {value: 0.148,     units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (bogie frame centre of gravity to wheelset centre)"}
  primary_spring_above_axle:      {value: 0.0,       units: m, status: assumed,  source: "parameter_notes section 1", note: "primary springs act at the axle-box centre height"}
  yaw_damper_series_stiffness:    {value: 10.0e+6,   units: N m-1, status: assumed, source: "math_probl_eng_2019_7163732 Table 2 (yaw damper series stiffness)", note: "value of Set C, another vehicle (huo2019 lists no yaw damper); the table does not say per which element: taken per damper, one damper per bogie side, an assumed reading"}
  yaw_damper_damping:             {value: 300.0e+3,  units: N s m-1, status: assumed, source: "math_probl_eng_2019_7163732 Table 2 (yaw damper damping before blow-off)", note: "value of Set C, another vehicle; per damper, one per bogie side, an assumed reading"}
  yaw_damper_blowoff_force:       {value: 3.0e+3,    units: N, status: assumed, source: "math_probl_eng_2019_7163732 Table 2 (yaw damper blow-off force)", note: "value of Set C, another vehicle; with the damping above it gives the printed blow-off velocity 0.01 m/s; per damper, an assumed reading"}
  yaw_damper_blowoff_damping:     {value: 20.0e+3,   units: N s m-1, status: assumed, source: "math_probl_eng_2019_7163732 Table 2 (yaw damper damping after blow-off)", note: "value of Set C, another vehicle; per damper, an assumed reading"}
  half_yaw_damper_span:           {value: 1.35,      units: m, status: verified, source: "math_probl_eng_2019_7163732 Table 2 (half of yaw damper arm)"}
