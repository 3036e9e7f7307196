# A 2.4 m ocean-crossing robot (MicroTransat class, e.g. the SeaLeon of paper 2).
# Only the length and displacement are published (BOATS.md); the rest is estimated
# by scaling the 1.8 m robot and by rules of thumb, as each source says.
# Geometry about the centre of mass (CM), body FLU: x forward; depth_ce down the fin, height_ce up the mast.
name: microtransat_2m4
description: 2.4 m MicroTransat-class ocean robot, single sail, deep ballast keel
hull:
  lwl:                {value: 2.30,  unit: m,  source: "est. LOA - 0.1 m"}
  loa:                {value: 2.40,  unit: m,  source: "BOATS.md"}
  beam:               {value: 0.55,  unit: m,  source: "est. LOA / 4.4 (seaworthy robot)"}
  canoe_draft:        {value: 0.16,  unit: m,  source: "est. Vol / (C_B LWL B_wl), C_B 0.42, B_wl 0.47 m"}
  mass:               {value: 75.0,  unit: kg, source: "BOATS.md (comparable MicroTransat boat)"}
  wetted_area:        {value: 1.08,  unit: m2, source: "est. Denny-Mumford 1.7 LWL T + Vol / T"}
  form_factor:        {value: 0.10,  unit: "1", source: "est. (1+k) = 1.10"}
  residuary_cr_max:   {value: 0.15,  unit: "1", source: "est. fit to DSYHS (see first_class_8)"}
  residuary_fn_half:  {value: 0.50,  unit: "1", source: "est. same fit"}
  residuary_exponent: {value: 7.0,   unit: "1", source: "est. same fit"}
  crossflow_cd:       {value: 0.8,   unit: "1", source: "est. Hoerner 2-D cross-flow drag"}
  gyradius_yaw:       {value: 0.60,  unit: m,  source: "est. 0.25 LOA"}
  linear_damping_time: {value: 40,   unit: s,  source: "est. low-speed viscous decay time"}
stability:
  heel_enabled: true
  gm:                 {value: 0.35,  unit: m,  source: "est. ~37 kg ballast (half the mass, BOATS.md) at 0.8 m draft"}
  gyradius_roll:      {value: 0.42,  unit: m,  source: "est. from ballast, hull and mast masses"}
  roll_damping_ratio: {value: 0.05,  unit: "1", source: "est. fraction of critical at rest"}
keel:
  area:               {value: 0.17,  unit: m2, source: "est. 1.8 m robot keel x (2.3/1.8)^2"}
  aspect_ratio:       {value: 3.7,   unit: "1", source: "est. as the 1.8 m robot"}
  end_plate_factor:   {value: 2.0,   unit: "1", source: "est. hull as a mirror plane"}
  x:                  {value: 0.05,  unit: m,  source: "est. keel CE just ahead of the CM"}
  depth_ce:           {value: 0.20,  unit: m,  source: "est. scaled from the 1.8 m robot"}
  cd0:                {value: 0.014, unit: "1", source: "est."}
  stall:              {value: 16,    unit: deg, source: "est."}
rudder:
  area:               {value: 0.041, unit: m2, source: "est. 1.8 m robot rudder x (2.3/1.8)^2"}
  aspect_ratio:       {value: 3.0,   unit: "1", source: "est."}
  end_plate_factor:   {value: 1.6,   unit: "1", source: "est. hull end plate with a root gap"}
  x:                  {value: -1.05, unit: m,  source: "est. near the aft end of the waterline"}
  depth_ce:           {value: 0.0,   unit: m,  source: "est. level with the CM"}
  cd0:                {value: 0.014, unit: "1", source: "est."}
  stall:              {value: 16,    unit: deg, source: "est."}
  max:                {value: 35,    unit: deg, source: "est. usual mechanical stop"}
  rate:               {value: 60,    unit: deg/s, source: "est. sealed high-torque servo (1 s for 60 deg)"}
sail:
  area:               {value: 1.2,   unit: m2, source: "est. sail area / Vol^(2/3) = 6.9 (robust ocean robot)"}
  aspect_ratio:       {value: 3.5,   unit: "1", source: "est. span 2.05 m"}
  end_plate_factor:   {value: 1.0,   unit: "1", source: "est. no reflection"}
  x:                  {value: 0.12,  unit: m,  source: "est. CE lead 0.07 m ahead of the keel CE"}
  height_ce:          {value: 1.15,  unit: m,  source: "est. 0.4 span above a 0.3 m boom, CM 0.25 m below WL"}
  cd0:                {value: 0.05,  unit: "1", source: "est. sail profile drag plus mast windage"}
  stall:              {value: 20,    unit: deg, source: "est. soft sail"}
  sheet_max:          {value: 90,    unit: deg, source: "est. free-swinging boom"}
  sheet_min:          {value: 15,    unit: deg, source: "est. boom on a short traveller plus the twist of a small cloth sail: no drive inside ~25 deg of the true wind, best VMG at 37-38 deg in 20 kn (BOATS.md: 45-55 deg typical)"}
  luff:               {value: 5,     unit: deg, source: "est. cloth: the luff flutters and the sail lifts fully only past about 10 deg of attack"}
