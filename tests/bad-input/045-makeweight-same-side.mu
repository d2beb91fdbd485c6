weight W = makeweight(dc: 2, crossover: 1, hf: 3)
