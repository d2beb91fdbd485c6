let u = multisine(omegas: [0.5, 2, 5], amplitudes: [1, 0.3])
