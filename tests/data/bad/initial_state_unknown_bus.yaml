cedplan: 1
name: bad corpus base
buses:
  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: 0.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 2, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 2.0}
  - {id: 3, kind: network, D_load: 0.01, pl_max: 1.0}
lines:
  - {from: 1, to: 2, B: 2.0, pmax: 1.5}
  - {from: 2, to: 3, B: 2.0, pmax: 1.5}
scenarios:
  - name: given-start
    duration: 10.0
    initial:
      pref: {1: 0.5}
      pload: {3: 0.5}
      state:
        angles: {1: 0.1, 2: 0.0, 3: -0.1, 7: 0.2}
