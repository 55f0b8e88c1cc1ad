cedplan: 1
name: two inverters on one line whose rating the injections can exceed
buses:
  - {id: 1, kind: inverter, R: 0.3, D_load: 0.01, pg_min: -1, pg_max: 1, pl_max: 2}
  - {id: 2, kind: inverter, R: 0.3, D_load: 0.01, pg_min: -1, pg_max: 1, pl_max: 2}
lines:
  - {from: 1, to: 2, B: 5, pmax: 2}
