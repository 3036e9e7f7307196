# A 1.8 m autonomous sailboat (small robot class, single mainsail, fin keel with bulb).
# Every value: {value, unit, source}. "est." names the rule used. Geometry about the
# centre of mass (CM), body FLU: x forward (negative aft); depth_ce down the fin, height_ce up the mast.
name: robot_1m8
description: 1.8 m autonomous sailboat (small robot class), mainsail only
hull:
  lwl:                {value: 1.80,  unit: m,  source: "BOATS.md"}
  loa:                {value: 1.90,  unit: m,  source: "est. LWL + 0.1 m overhangs"}
  beam:               {value: 0.40,  unit: m,  source: "est. LWL / 4.5"}
  canoe_draft:        {value: 0.13,  unit: m,  source: "est. Vol / (C_B LWL B_wl), C_B 0.40, B_wl 0.34 m"}
  mass:               {value: 33.0,  unit: kg, source: "BOATS.md: 0.0322 m3 x 1025 kg/m3"}
  wetted_area:        {value: 0.65,  unit: m2, source: "est. Denny-Mumford 1.7 LWL T + Vol / T"}
  form_factor:        {value: 0.10,  unit: "1", source: "est. (1+k) = 1.10"}
  residuary_cr_max:   {value: 0.15,  unit: "1", source: "est. fit to DSYHS (see first_class_8)"}
  residuary_fn_half:  {value: 0.50,  unit: "1", source: "est. same fit"}
  residuary_exponent: {value: 7.0,   unit: "1", source: "est. same fit"}
  crossflow_cd:       {value: 0.8,   unit: "1", source: "est. Hoerner 2-D cross-flow drag"}
  gyradius_yaw:       {value: 0.48,  unit: m,  source: "est. 0.25 LOA"}
  linear_damping_time: {value: 30,   unit: s,  source: "est. low-speed viscous decay time"}
stability:
  heel_enabled: true
  gm:                 {value: 0.28,  unit: m,  source: "est. 13 kg bulb at 0.65 m draft: KG 0.23 m below WL; BM 0.10 m"}
  gyradius_roll:      {value: 0.37,  unit: m,  source: "est. from the bulb, hull and mast masses"}
  roll_damping_ratio: {value: 0.05,  unit: "1", source: "est. fraction of critical at rest"}
keel:
  area:               {value: 0.105, unit: m2, source: "BOATS.md"}
  aspect_ratio:       {value: 3.7,   unit: "1", source: "BOATS.md AR 7.4 read as the effective (mirrored) AR: span 0.62 m fits the 0.7 m draft"}
  end_plate_factor:   {value: 2.0,   unit: "1", source: "BOATS.md AR 7.4 = 2 x geometric (hull as mirror plane)"}
  x:                  {value: 0.05,  unit: m,  source: "est. keel CE just ahead of the CM"}
  depth_ce:           {value: 0.15,  unit: m,  source: "est. keel CE 0.36 m below WL, CM 0.21 m below WL (bulb)"}
  cd0:                {value: 0.015, unit: "1", source: "est. thin section at low Reynolds number"}
  stall:              {value: 16,    unit: deg, source: "est. AR_e 7.4 fin"}
rudder:
  area:               {value: 0.025, unit: m2, source: "BOATS.md"}
  aspect_ratio:       {value: 3.0,   unit: "1", source: "est. span 0.27 m, chord 0.09 m"}
  end_plate_factor:   {value: 1.6,   unit: "1", source: "est. hull end plate with a root gap"}
  x:                  {value: -0.80, unit: m,  source: "est. near the aft end of the waterline"}
  depth_ce:           {value: 0.0,   unit: m,  source: "est. rudder CE 0.2 m below WL, level with the CM"}
  cd0:                {value: 0.015, unit: "1", source: "est. as the keel"}
  stall:              {value: 16,    unit: deg, source: "est."}
  max:                {value: 35,    unit: deg, source: "est. usual mechanical stop"}
  rate:               {value: 120,   unit: deg/s, source: "est. standard hobby servo under load (0.5 s for 60 deg)"}
sail:
  area:               {value: 0.432, unit: m2, source: "BOATS.md: P 1.35 m x E 0.64 m / 2"}
  aspect_ratio:       {value: 4.2,   unit: "1", source: "P^2 / area (BOATS.md geometry)"}
  end_plate_factor:   {value: 1.0,   unit: "1", source: "est. boom well above the deck: no reflection"}
  x:                  {value: 0.10,  unit: m,  source: "est. CE lead 0.05 m ahead of the keel CE"}
  height_ce:          {value: 0.85,  unit: m,  source: "est. boom 0.2 m above WL + P/3, above a CM 0.21 m below WL"}
  cd0:                {value: 0.05,  unit: "1", source: "est. sail profile drag plus mast windage"}
  stall:              {value: 20,    unit: deg, source: "est. soft sail"}
  sheet_max:          {value: 90,    unit: deg, source: "est. free-swinging boom on a sail winch"}
  sheet_min:          {value: 15,    unit: deg, source: "est. boom on a short traveller plus the twist of a small cloth sail: no drive inside ~25 deg of the true wind, best VMG at 37-38 deg in 20 kn (BOATS.md: 45-55 deg typical)"}
  luff:               {value: 5,     unit: deg, source: "est. cloth: the luff flutters and the sail lifts fully only past about 10 deg of attack"}
