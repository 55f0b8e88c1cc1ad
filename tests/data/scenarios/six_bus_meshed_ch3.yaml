# Chapter 3's six-bus meshed network (Fig. 3.3; lines as examples/six_bus_meshed.yaml) for
# Simulations 3.1-3.4 (tests/simulation/test_chapter3_scenarios.cpp). SPEC §12: Chapter 3 does not
# give the network buses' D'; Simulation 3.2's slip groups {1,2,4} | {3,5,6} appear with D' = 1.0
# there, used here. Chapter 3 has no operating range: the range below only admits the inputs.
# The inputs of each simulation are this file's reading (stated in the test).
cedplan: 1
name: six-bus meshed network, Chapter 3 (Fig. 3.3, D' = 1.0 at the network buses)
buses:
  - {id: 1, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: -2.0, pg_max: 2.0, pl_max: 1.0}
  - {id: 2, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: -2.0, pg_max: 2.0, pl_max: 1.0}
  - {id: 3, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: -2.0, pg_max: 2.0, pl_max: 1.0}
  - {id: 4, kind: network, D_load: 1.0, pg_min: 0.0, pg_max: 0.0, pl_max: 2.0}
  - {id: 5, kind: network, D_load: 1.0, pg_min: 0.0, pg_max: 0.0, pl_max: 2.0}
  - {id: 6, kind: network, D_load: 1.0, pg_min: 0.0, pg_max: 0.0, pl_max: 2.0}
lines:
  - {from: 4, to: 1, B: 3.0, pmax: 2.5}
  - {from: 4, to: 2, B: 3.0, pmax: 2.5}
  - {from: 5, to: 3, B: 3.0, pmax: 2.5}
  - {from: 5, to: 4, B: 1.0, pmax: 0.8}
  - {from: 6, to: 4, B: 0.5, pmax: 0.4}
  - {from: 6, to: 5, B: 2.5, pmax: 2.0}
scenarios:
  # 3.1: a load step the network can carry: synchronizes at the predicted COM frequency.
  - name: sim-3.1
    duration: 60.0
    initial: {pref: {1: 0.5, 2: 0.5, 3: 0.5}, pload: {4: 0.5, 5: 0.5, 6: 0.5}}
    steps:
      - {at: 1.0, pload: {6: 1.5}}
  # 3.2: from rest to inputs Theorem 3.1 excludes across the cut {5-4, 6-4}: {1,2,4} | {3,5,6} slip.
  - name: sim-3.2
    duration: 30.0
    steps:
      - {at: 1.0, pref: {1: 1.0, 2: 1.0, 3: -1.0}, pload: {5: 0.5, 6: 0.5}}
  # 3.3: inputs with an equilibrium, started with {3,5,6} 3 rad ahead of {1,2,4}: separates
  # (5-4 and 6-4 cross pi) and resynchronizes one turn on.
  - name: sim-3.3
    duration: 60.0
    initial:
      pref: {3: 1.0}
      pload: {4: 1.0}
      state:
        angles: {1: 0.0, 2: 0.0, 3: 3.0, 4: 0.0, 5: 3.0, 6: 3.0}
  # 3.4: the winding-number-1 equilibrium theta45 = 5pi/6, theta56 = pi/3, theta46 = -5pi/6 of
  # these inputs (zero frequency; inverter angles from their lines' flows), bus 6 moved by
  # +0.01 rad: it leaves the unstable equilibrium for the stable one.
  - name: sim-3.4
    duration: 60.0
    initial:
      pref: {1: 0.125, 2: 0.125, 3: 1.6650635094610964}
      pload: {6: 1.9150635094610964}
      state:
        angles: {1: 0.041678732422577865, 2: 0.041678732422577865, 3: -2.029605462565643,
                 4: 0.0, 5: -2.6179938779914944, 6: -3.6551914291880925}
