# expect: line=9 field=figures[0].rows.ReDyn message=the row has 2 values for 3 metrics
paper: a paper
units: {sigma_la: m/s^2, sigma_aa: rad/s^2, kappa_max: 1/m}
figures:
  - {name: Table II, entry: IV-B, kind: metrics, metrics: [sigma_la, sigma_aa, kappa_max],
     rows: {EMMa: [1.0, 2.0, 3.0],
            # one value missing
            # (the error points here)
            ReDyn: [1.0, 2.0]}}
