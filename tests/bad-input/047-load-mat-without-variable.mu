let A = load("plant.mat")
