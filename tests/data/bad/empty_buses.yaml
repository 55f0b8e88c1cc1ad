cedplan: 1
buses: []
lines: []
