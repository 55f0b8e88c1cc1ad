cedplan: 1
name: one bus mapping reused through an anchor, so two buses share id 1
buses:
  - &bus {id: 1, kind: inverter, R: 0.5, D_load: 0.01, pg_min: 0, pg_max: 1, pl_max: 1}
  - *bus
lines:
  - {from: 1, to: 1, B: 10, pmax: 5}
