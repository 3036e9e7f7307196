# first_class_8: derived by `sailbot boat derive config/boats/dims/first_class_8.yaml --out config/boats/first_class_8.yaml --force`
# (regenerate after a recalibration: the GM and crew-arm rules use the generic coefficients).
# Every value: {value, unit, source}; the source names the rule (sail_sim.derive.rules).
name: "first_class_8"
description: "Beneteau First Class 8 (7.79 m LOA fin keel), the HIL boat of Akiyama et al. 2023; from BOATS.md by sailbot boat derive"
hull:
  lwl:                 {value: 7.1, unit: "m", source: "given: DIMS lwl"}
  loa:                 {value: 7.785, unit: "m", source: "given: DIMS loa"}
  beam:                {value: 2.49, unit: "m", source: "given: DIMS beam"}
  canoe_draft:         {value: 0.2784, unit: "m", source: "derived: Tc = Vc / (Cp Cm LWL BWL), Cm = 0.72, Vc = 0.96 (displacement + crew) / rho"}
  mass:                {value: 1430.0, unit: "kg", source: "given: DIMS displacement (the crew is in section crew)"}
  wetted_area:         {value: 10.8219, unit: "m2", source: "derived: canoe body Sc (Gerritsma et al. 1992); keel and rudder friction is in their cd0"}
  form_factor:         {value: 0.1, unit: "1", source: "derived: (1 + k) = 1.10 for yacht canoe bodies (L&E sec. 5)"}
  residuary_cr_max:    {value: 0.0, unit: "1", source: "unused: canoe_body gives the DSYHS residuary resistance"}
  residuary_fn_half:   {value: 0.5, unit: "1", source: "unused: canoe_body gives the DSYHS residuary resistance"}
  residuary_exponent:  {value: 7.0, unit: "1", source: "unused: canoe_body gives the DSYHS residuary resistance"}
  crossflow_cd:        {value: 0.8, unit: "1", source: "derived: Hoerner 2-D cross-flow drag of a round-bilge section"}
  gyradius_yaw:        {value: 1.9463, unit: "m", source: "derived: 0.25 LOA"}
  linear_damping_time: {value: 100.0, unit: "s", source: "derived: low-speed viscous decay time (M_ii / D_ii)"}
canoe_body:
  bwl:        {value: 2.0916, unit: "m", source: "derived: BWL = 0.84 beam (L&E sec. 3)"}
  tc:         {value: 0.2784, unit: "m", source: "derived: Tc = Vc / (Cp Cm LWL BWL), Cm = 0.72, Vc = 0.96 (displacement + crew) / rho"}
  cp:         {value: 0.56, unit: "1", source: "derived: Cp = 0.56, DSYHS mid-range (K&S 1998)"}
  lcb:        {value: 0.535, unit: "1", source: "derived: LCB = 0.535 LWL from the bow, DSYHS mid-range (K&S 1998)"}
  lcf:        {value: 0.555, unit: "1", source: "derived: LCF = 0.555 LWL from the bow, DSYHS mid-range (K&S 1998)"}
  waterplane: {value: 10.2467, unit: "m2", source: "derived: Aw = 0.69 LWL BWL (L&E sec. 3)"}
  wetted:     {value: 10.8219, unit: "m2", source: "derived: Sc = (1.97 + 0.171 BWL/Tc)(0.65/Cm)^(1/3) sqrt(Vc LWL) (Gerritsma 1992)"}
stability:
  heel_enabled:       true
  gm:                 {value: 0.852, unit: "m", source: "derived: GM = BM - 0.403 draft, BM = 0.04 LWL BWL^3 / Vol (L&E sec. 4); generic coefficient, calibrated (sail_sim/data/calibration.json)"}
  gyradius_roll:      {value: 0.9462, unit: "m", source: "derived: 0.38 beam (ballast keel and mast)"}
  roll_damping_ratio: {value: 0.05, unit: "1", source: "derived: fraction of critical at rest"}
crew:
  mass:     {value: 350.0, unit: "kg", source: "given: DIMS crew (ORC: crew weight on the rail)"}
  rail_arm: {value: 1.1205, unit: "m", source: "derived: 0.45 beam; generic coefficient, calibrated (sail_sim/data/calibration.json)"}
keel:
  area:             {value: 1.0126, unit: "m2", source: "derived: keel = 0.68 of appendages; keel + rudder = (wetted surface - Sc) / 2, Sc by Gerritsma et al. 1992 (L&E eq. 5.17)"}
  aspect_ratio:     {value: 1.7249, unit: "1", source: "derived: span^2 / area, span = draft - canoe draft"}
  end_plate_factor: {value: 2.0, unit: "1", source: "derived: hull as a mirror plane doubles the effective AR"}
  x:                {value: 0.0994, unit: "m", source: "derived: keel CE 0.014 LWL forward of the CM"}
  depth_ce:         {value: 0.8731, unit: "m", source: "derived: canoe draft + 0.45 span"}
  cd0:              {value: 0.012, unit: "1", source: "derived: NACA 63-012 section 0.008 x 1.5 (junction, roughness)"}
  stall:            {value: 22.0, unit: "deg", source: "derived: low-AR fins stall late (Whicker & Fehlner)"}
rudder:
  area:             {value: 0.4765, unit: "m2", source: "derived: rudder = 0.32 of appendages; keel + rudder = (wetted surface - Sc) / 2, Sc by Gerritsma et al. 1992 (L&E eq. 5.17)"}
  aspect_ratio:     {value: 2.6483, unit: "1", source: "derived: span^2 / area, span = 0.85 keel span"}
  end_plate_factor: {value: 1.6, unit: "1", source: "derived: hull end plate with a root gap"}
  x:                {value: -3.266, unit: "m", source: "derived: rudder stock 0.46 LWL aft of the CM"}
  depth_ce:         {value: 0.5055, unit: "m", source: "derived: 0.45 span below the hull"}
  cd0:              {value: 0.012, unit: "1", source: "derived: as the keel"}
  stall:            {value: 18.0, unit: "deg", source: "derived: spade rudder"}
  max:              {value: 35.0, unit: "deg", source: "derived: usual mechanical stop"}
  rate:             {value: 20.0, unit: "deg/s", source: "derived: tiller autopilot ram"}
sail:
  area:             {value: 38.9, unit: "m2", source: "derived: main + genoa"}
  aspect_ratio:     {value: 2.5475, unit: "1", source: "derived: rig span^2 / (main + genoa)"}
  end_plate_factor: {value: 1.3, unit: "1", source: "derived: deck and hull partly close the foot gap"}
  x:                {value: -0.284, unit: "m", source: "derived: CE 0.04 LWL aft of the CM (neutral helm on a reach)"}
  height_ce:        {value: 4.3206, unit: "m", source: "derived: freeboard 0.09 LOA + 0.4 P above the waterline"}
  cd0:              {value: 0.05, unit: "1", source: "unused: the sail plan (ORC tables) replaces the single-wing sail"}
  stall:            {value: 20.0, unit: "deg", source: "unused: the sail plan (ORC tables) replaces the single-wing sail"}
  sheet_max:        {value: 85.0, unit: "deg", source: "derived: boom against the shrouds"}
  sheet_min:        {value: 15.0, unit: "deg", source: "derived: headsail sheeting angle 10-12 deg on the side deck plus the sag of a cloth sail (L&E sec. 8): no drive inside ~25 deg of the true wind (BOATS.md)"}
  luff:             {value: 5.0, unit: "deg", source: "derived: cloth luffing band: the set lifts only past about 5 deg of attack"}
sail_plan:
  main:           {value: 21.0, unit: "m2", source: "given: DIMS main"}
  headsail:       {value: 17.9, unit: "m2", source: "given: DIMS genoa"}
  spinnaker:      {value: 46.7, unit: "m2", source: "given: DIMS spinnaker (the larger of the two spinnakers is flown)"}
  spinnaker_asym: {value: 0.0, unit: "m2", source: "given: DIMS spinnaker_asym (the larger of the two spinnakers is flown)"}
  rig_span:       {value: 9.9548, unit: "m", source: "derived: rig span = 1.1 P (boom above the deck), P = sqrt(3.9 main) (L&E sec. 8)"}
  hoist_time:     {value: 15.0, unit: "s", source: "derived: 8 s + 0.15 s/m2 of spinnaker (crew hoist or drop, est.)"}
  reef_min:       {value: 0.6, unit: "1", source: "derived: two slab reefs in the main and a partly furled headsail leave about 0.6 of the hoist (est.; the VPP picks the reef per cell, sail_sim.vpp.sail_sets)"}
  reef_time:      {value: 12.3, unit: "s", source: "derived: 6 s + 0.3 s/m2 of main to take in (or shake out) the deepest reef (crew, est.)"}
