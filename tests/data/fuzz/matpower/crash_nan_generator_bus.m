function mpc = two_bus
mpc.version = '2';
	Qmax	Qmin	Vg	mBase	status	Pmax	Pmin
mpc.gen = [NaN	50	0	30	-30	1	100	1	100	0;
];
%	fbus	tbus	r	x	b	rateAIrateB	rateC	ratio	angle	status	angmin	angmax
mpc.branch = [
	1	2	0.01	0.1	0	80	80	80	0	0	1	-360	360;
];
