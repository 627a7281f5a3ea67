# expect: line=3 field=units.kapa_max message=unknown metric 'kapa_max'; did you mean 'kappa_max'?
paper: a paper
units: {sigma_la: m/s^2, kapa_max: 1/m}
figures: []
