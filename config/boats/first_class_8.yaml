# Bénéteau First Class 8: the paper-2 boat (8 m fin-keel cruiser-racer, Finot design).
# Every value: {value, unit, source}. "est." names the rule used. Geometry about the
# centre of mass (CM), body FLU: x forward (negative aft); depth_ce down the fin, height_ce up the mast.
name: first_class_8
description: Beneteau First Class 8 (7.79 m LOA fin keel), the HIL boat of Akiyama et al. 2023
hull:
  lwl:                {value: 7.10,  unit: m,  source: "builder data (Finot), BOATS.md"}
  loa:                {value: 7.785, unit: m,  source: "ORC certificates, BOATS.md"}
  beam:               {value: 2.49,  unit: m,  source: "builder data, BOATS.md"}
  canoe_draft:        {value: 0.28,  unit: m,  source: "est. Vol / (C_B LWL B_wl), C_B 0.37, B_wl 0.85 beam"}
  mass:               {value: 1430,  unit: kg, source: "builder data / ORC 1400-1467 kg, BOATS.md (mid value)"}
  wetted_area:        {value: 13.8,  unit: m2, source: "ORC, BOATS.md"}
  form_factor:        {value: 0.10,  unit: "1", source: "est. (1+k) = 1.10, typical for yacht canoe bodies"}
  residuary_cr_max:   {value: 0.15,  unit: "1", source: "est. fit to DSYHS R_R/(rho g Vol): 0.004 @Fn0.3, 0.026 @0.4, 0.075 @0.5"}
  residuary_fn_half:  {value: 0.50,  unit: "1", source: "est. same fit (Froude number of half cr_max)"}
  residuary_exponent: {value: 7.0,   unit: "1", source: "est. same fit"}
  crossflow_cd:       {value: 0.8,   unit: "1", source: "est. Hoerner 2-D cross-flow drag of a shallow round-bilge section"}
  gyradius_yaw:       {value: 1.95,  unit: m,  source: "est. 0.25 LOA"}
  linear_damping_time: {value: 100,  unit: s,  source: "est. low-speed viscous decay time (M_ii / D_ii)"}
stability:
  heel_enabled: true
  gm:                 {value: 1.30,  unit: m,  source: "est. BM = 0.045 LWL B_wl^3 / Vol = 2.1 m, less KG - KB = 0.8 m"}
  gyradius_roll:      {value: 0.95,  unit: m,  source: "est. 0.38 beam (ballast keel and mast)"}
  roll_damping_ratio: {value: 0.05,  unit: "1", source: "est. fraction of critical at rest (keel adds speed-dependent damping)"}
keel:
  area:               {value: 1.35,  unit: m2, source: "est. Freedom 25 keel 1.0 m2 scaled by (7.10/6.1)^2 (BOATS.md)"}
  aspect_ratio:       {value: 1.29,  unit: "1", source: "est. span^2 / area, span = draft 1.6 m - canoe draft 0.28 m"}
  end_plate_factor:   {value: 2.0,   unit: "1", source: "est. hull as a mirror plane doubles the effective AR"}
  x:                  {value: 0.10,  unit: m,  source: "est. keel CE 0.1 m forward of the CM"}
  depth_ce:           {value: 0.85,  unit: m,  source: "est. canoe draft + 0.45 span, below a CM near the waterline"}
  cd0:                {value: 0.012, unit: "1", source: "est. NACA 63-012 section 0.008 x 1.5 (junction, roughness)"}
  stall:              {value: 22,    unit: deg, source: "est. low-AR fins stall late (Whicker & Fehlner)"}
rudder:
  area:               {value: 0.65,  unit: m2, source: "est. Freedom 25 rudder 0.48 m2 scaled by (7.10/6.1)^2 (BOATS.md)"}
  aspect_ratio:       {value: 2.2,   unit: "1", source: "est. span 1.2 m, mean chord 0.54 m"}
  end_plate_factor:   {value: 1.6,   unit: "1", source: "est. hull end plate with a root gap"}
  x:                  {value: -3.30, unit: m,  source: "est. rudder stock near the aft end of the waterline (0.46 LWL aft)"}
  depth_ce:           {value: 0.70,  unit: m,  source: "est. 0.45 span below the hull"}
  cd0:                {value: 0.012, unit: "1", source: "est. as the keel"}
  stall:              {value: 18,    unit: deg, source: "est. spade rudder, AR_e 3.5"}
  max:                {value: 35,    unit: deg, source: "est. usual mechanical stop"}
  rate:               {value: 20,    unit: deg/s, source: "est. tiller autopilot ram, about 1.7 s stop to stop"}
sail:
  area:               {value: 38.9,  unit: m2, source: "main 21.0 + genoa 17.9 m2 (builder/ORC mid values, BOATS.md)"}
  aspect_ratio:       {value: 2.3,   unit: "1", source: "est. sail-plan span 9.5 m squared / area"}
  end_plate_factor:   {value: 1.3,   unit: "1", source: "est. deck and hull partly close the foot gap"}
  x:                  {value: -0.30, unit: m,  source: "est. placed for a neutral helm on a 5 m/s beam reach in this model (weather helm grows with heel)"}
  height_ce:          {value: 4.0,   unit: m,  source: "est. 0.38 of the sail-plan span above the deck, 0.6 m deck height"}
  cd0:                {value: 0.05,  unit: "1", source: "est. sail profile drag plus mast, rigging and topsides windage"}
  stall:              {value: 20,    unit: deg, source: "est. soft sail, peak C_L about 1.3"}
  sheet_max:          {value: 85,    unit: deg, source: "est. boom against the shrouds"}
  sheet_min:          {value: 15,    unit: deg, source: "est. genoa sheeting angle with the lead on the side deck, plus the sag of a cloth sail: no drive inside ~25 deg of the true wind (BOATS.md sanity limit), at ~4 % of upwind VMG"}
  luff:               {value: 5,     unit: deg, source: "est. cloth: the luff flutters and the sail lifts fully only past about 10 deg of attack"}
