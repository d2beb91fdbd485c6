let A [1 2]
