cedplan: 1
name: no buses
lines: []
