# Simulation 6.5's network (tests/simulation/test_chapter6_scenarios.cpp): examples/grid_tied3.yaml
# with a conductance on every line, G = 0.2 B (R/X = 0.2). The text's Table 6.7 values are not
# restated in SPEC; this ratio is this file's reading. Same range and Table 6.6 scenario.
cedplan: 1
name: lossy three-bus grid-tied microgrid (Fig. 6.5 with G = 0.2 B, Table 6.6 scenario)
buses:
  - {id: 1, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: 0.0, pg_max: 1.0, pl_max: 5.0}
  - {id: 2, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: -2.0, pg_max: 2.0, pl_max: 6.0}
  - {id: 3, kind: network, D_load: 0.001, pg_min: 0.0, pg_max: 0.0, pl_max: 6.0}
  - {id: 4, kind: infinite, pl_max: 0.0}
lines:
  - {from: 1, to: 2, B: 20.0, G: 4.0, pmax: 7.0}
  - {from: 2, to: 3, B: 20.0, G: 4.0, pmax: 7.0}
  - {from: 2, to: 4, B: 4.0, G: 0.8, pmax: 3.5}
scenarios:
  - name: table-6.6
    duration: 35.0
    initial:
      pref: {1: 0.0, 2: 0.0}
      pload: {1: 0.0, 2: 0.0, 3: 0.0}
    steps:
      - {at: 5.0, pref: {1: 1.0}}
      - {at: 15.0, pload: {3: 1.0}}
      - {at: 25.0, pload: {3: 6.0}}
