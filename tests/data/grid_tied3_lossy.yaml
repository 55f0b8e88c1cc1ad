# The lossy variant of Simulations 6.5/6.6 (issue 14 item 3): examples/grid_tied3.yaml with a lossy tie
# line 2-4 (G = 0.5 B, our reading: the text gives no R/X) limited to pmax = 1.8 (the limit the text
# judges line 2-4 by). Simulation only: the design's guarantees are for the lossless model.
cedplan: 1
name: lossy three-bus grid-tied microgrid (Simulations 6.5/6.6 variant, G = 0.5 B on 2-4)
buses:
  - {id: 1, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: 0.0, pg_max: 1.0, pl_max: 5.0}
  - {id: 2, kind: inverter, R: 0.3141592653589793, D_load: 0.001, pg_min: -2.0, pg_max: 2.0, pl_max: 6.0}
  - {id: 3, kind: network, D_load: 0.001, pg_min: 0.0, pg_max: 0.0, pl_max: 6.0}
  - {id: 4, kind: infinite, pl_max: 0.0}
lines:
  - {from: 1, to: 2, B: 20.0, pmax: 7.0}
  - {from: 2, to: 3, B: 20.0, pmax: 7.0}
  - {from: 2, to: 4, B: 4.0, G: 2.0, pmax: 1.8}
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
