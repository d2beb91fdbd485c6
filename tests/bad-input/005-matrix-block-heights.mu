let A = [eye(2) [1; 2; 3]]
