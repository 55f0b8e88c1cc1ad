cedplan: 1
name: two inverters, one line, flow style
buses: [{id: a, kind: inverter, R: 0.5, D_load: 0.01, pg_min: -1, pg_max: 1, pl_max: 1}, {id: b, kind: inverter, R: 0.5, D_load: 0.01, pg_min: -1, pg_max: 1, pl_max: 1}]
lines: [{from: a, to: b, B: 10, pmax: 5}]
