"""pymunk 2D pick-and-place domains sharing one world and three controllers."""
