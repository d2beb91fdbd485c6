let x = 2 * )
