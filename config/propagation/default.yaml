method: projection
potts: 2.5
